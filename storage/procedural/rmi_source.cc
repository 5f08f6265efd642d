// "rmi": two fluids separated by a perturbed, turbulent mixing zone (procedural_source.h).
//
// Time model (τ = timestep / (timesteps − 1) ∈ [0, 1]; lengths in normalized units, a voxel
// coordinate divided by the largest dimension − 1; Lz = the z extent in those units):
//   interface H(x, y)     RmiInterface around mid = 0.45 Lz, amplitude L = Lz (0.03 + 0.24 τ^0.8);
//   turbulence n(x, y, z) value noise in [−1, 1], octaves of 24, 48, 96, 192 cells per unit with
//                         weights 1, ½, ¼, ⅛; octave k ≥ 1 fades in over τ ∈ [(k−1)/3, k/3]; octaves
//                         finer than 2 voxels per cell are left out; the lattice drifts in z with τ;
//   field                 s = (ζ − H + A n) / δ with A = 0.3 L, δ = max(0.15 L, 1.5 voxels);
//                         u = Fade(clamp((1 − s) / 2, 0, 1)): 1 (heavy) for s ≤ −1, 0 (light) for s ≥ 1.
// Voxels beyond the reach A + δ of the interface (|ζ − H| ≥ A + δ) are pure fluid: whole rows
// of them are filled without looking at H, and noise is evaluated only on the runs of voxels
// within reach, which keeps large volumes cheap.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "storage/procedural/field_source.h"
#include "storage/procedural/lattice_noise.h"
#include "storage/procedural/procedural_kinds.h"
#include "storage/procedural/rmi_interface.h"

namespace voxstore::procedural {
namespace {

constexpr int kOctaves = 4;
constexpr double kBaseCellsPerUnit = 24;
constexpr float kOctaveWeightSum = 1 + 0.5f + 0.25f + 0.125f;
constexpr uint64_t kTurbulenceSalt = 0x524D495455524255ull;  // "RMITURBU"

struct Octave {
  uint64_t seed;
  double cells_per_voxel;  // lattice cells per voxel step
  double offset_y, offset_z;
  float weight;                        // already divided by kOctaveWeightSum; 0 = left out
  std::optional<ValueNoiseRows> rows;  // set when weight > 0
};

double Tau(const ProceduralSpec& spec) {
  return spec.timesteps > 1 ? static_cast<double>(spec.timestep) / (spec.timesteps - 1) : 0.0;
}

class RmiSource final : public FieldSource {
 public:
  explicit RmiSource(const ProceduralSpec& spec)
      : FieldSource(SpecInfo(spec), spec.threads, SpecDescription(spec)),
        unit_(static_cast<double>(std::max({spec.dims.x, spec.dims.y, spec.dims.z}) - 1)) {
    const double tau = Tau(spec);
    const double lz = static_cast<double>(spec.dims.z - 1) / unit_;
    const double amplitude = lz * (0.03 + 0.24 * std::pow(tau, 0.8));
    displacement_ = static_cast<float>(0.3 * amplitude);
    const double delta = std::max(0.15 * amplitude, 1.5 / unit_);
    inv_delta_ = static_cast<float>(1 / delta);
    reach_ = displacement_ + static_cast<float>(delta);
    interface_ = RmiInterface::Build(spec.dims, spec.seed, tau, 0.45 * lz, amplitude, spec.threads);
    SplitMix rng(Mix64(spec.seed ^ kTurbulenceSalt));
    for (int k = 0; k < kOctaves; ++k) {
      Octave& o = octaves_[k];
      o.seed = rng.Next();
      o.cells_per_voxel = kBaseCellsPerUnit * std::ldexp(1.0, k) / unit_;
      const double offset_x = rng.Uniform(0, 1024);
      o.offset_y = rng.Uniform(0, 1024);
      o.offset_z = rng.Uniform(0, 1024) + 2.0 * (k + 1) * tau;  // drift: the turbulence moves with time
      const double fade_in = k == 0 ? 1.0 : std::clamp(3 * tau - (k - 1), 0.0, 1.0);
      const bool resolved = o.cells_per_voxel <= 0.5;
      o.weight = resolved ? static_cast<float>(std::ldexp(fade_in, -k)) / kOctaveWeightSum : 0.0f;
      if (o.weight > 0) o.rows.emplace(offset_x, o.cells_per_voxel, spec.dims.x);
    }
  }

 protected:
  void FillRow(int64_t y, int64_t z, float* row) const override {
    const int64_t nx = info().dims.x;
    const float zeta = static_cast<float>(static_cast<double>(z) / unit_);
    const bool all_heavy = zeta <= interface_.RowMin(y) - reach_;
    if (all_heavy || zeta >= interface_.RowMax(y) + reach_) {
      std::fill(row, row + nx, all_heavy ? 1.0f : 0.0f);
      return;
    }
    const float* h = interface_.Row(y);
    std::vector<float> noise(static_cast<size_t>(nx), 0.0f), corners;
    for (int64_t x = 0; x < nx;) {
      if (std::abs(zeta - h[x]) >= reach_) {  // beyond the reach of the noise: pure fluid
        row[x] = zeta < h[x] ? 1.0f : 0.0f;
        ++x;
        continue;
      }
      int64_t end = x + 1;
      while (end < nx && std::abs(zeta - h[end]) < reach_) ++end;
      for (const Octave& o : octaves_) {
        if (o.weight == 0) continue;
        o.rows->AddRow(o.seed, o.offset_y + static_cast<double>(y) * o.cells_per_voxel,
                       o.offset_z + static_cast<double>(z) * o.cells_per_voxel, o.weight, x, end,
                       noise.data(), &corners);
      }
      for (; x < end; ++x) {
        const float s = (zeta - h[x] + displacement_ * noise[x]) * inv_delta_;
        row[x] = Fade(std::clamp(0.5f - 0.5f * s, 0.0f, 1.0f));
      }
    }
  }

 private:
  const double unit_;  // voxels per normalized unit
  float displacement_ = 0, inv_delta_ = 0, reach_ = 0;
  RmiInterface interface_;
  Octave octaves_[kOctaves];
};

}  // namespace

std::unique_ptr<VolumeSource> NewRmiSource(const ProceduralSpec& spec) {
  return std::make_unique<RmiSource>(spec);
}

}  // namespace voxstore::procedural
