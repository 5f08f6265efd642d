// "noise": white noise, u = HashToUnit(hash of (seed, timestep, x, y, z)) (procedural_source.h).
#include "storage/procedural/field_source.h"
#include "storage/procedural/lattice_noise.h"
#include "storage/procedural/procedural_kinds.h"

namespace voxstore::procedural {
namespace {

constexpr uint64_t kNoiseSalt = 0x574849544E4F4953ull;  // "WHITNOIS"

class NoiseSource final : public FieldSource {
 public:
  explicit NoiseSource(const ProceduralSpec& spec)
      : FieldSource(SpecInfo(spec), spec.threads, SpecDescription(spec)),
        key_(Mix64(Mix64(spec.seed ^ kNoiseSalt) ^ static_cast<uint64_t>(spec.timestep))) {}

 protected:
  void FillRow(int64_t y, int64_t z, float* row) const override {
    for (int64_t x = 0; x < info().dims.x; ++x) row[x] = HashToUnit(HashPoint(key_, x, y, z));
  }

 private:
  const uint64_t key_;
};

}  // namespace

std::unique_ptr<VolumeSource> NewNoiseSource(const ProceduralSpec& spec) {
  return std::make_unique<NoiseSource>(spec);
}

}  // namespace voxstore::procedural
