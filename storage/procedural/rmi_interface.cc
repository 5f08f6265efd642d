#include "storage/procedural/rmi_interface.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "storage/base/parallel.h"
#include "storage/procedural/lattice_noise.h"

namespace voxstore::procedural {
namespace {

constexpr int kLongModes = 8;
constexpr int kShortModes = 40;
constexpr double kShortMin = 6, kShortMax = 96, kFineFrom = 16;
constexpr uint64_t kModeSalt = 0x524D494D4F444553ull;  // "RMIMODES"

struct Mode {
  int64_t kx, ky;  // waves per period along x and y
  double phase;
  double amplitude;  // at this time step; 0 when the mode is off or unresolved
};

double SmoothStep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Draws every mode's parameters in a fixed order (independent of τ and dims, so the modes are the
// same at every time step and resolution), then sets this step's amplitudes.
std::vector<Mode> DrawModes(const Dims& dims, uint64_t seed, double tau) {
  SplitMix rng(Mix64(seed ^ kModeSalt));
  std::vector<Mode> modes;
  for (int m = 0; m < kLongModes + kShortModes; ++m) {
    const bool is_long = m < kLongModes;
    const double jitter = rng.Uniform();
    const double kappa =
        is_long ? 1 + 3 * jitter
                : kShortMin * std::pow(kShortMax / kShortMin, (m - kLongModes + jitter) / kShortModes);
    const double angle = rng.Uniform(0, 2 * std::numbers::pi);
    const double phase = rng.Uniform(0, 2 * std::numbers::pi);
    double amplitude = rng.Uniform(0.5, 1.0) * (is_long ? 1 / kappa : 0.35 / std::sqrt(kappa));
    int64_t kx = std::lround(kappa * std::cos(angle)), ky = std::lround(kappa * std::sin(angle));
    if (kx == 0 && ky == 0) kx = 1;
    if (kappa > kFineFrom) {  // fine modes switch on in order of wave number as τ grows
      const double p = std::log(kappa / kFineFrom) / std::log(kShortMax / kFineFrom);
      amplitude *= SmoothStep((tau - 0.8 * p) / 0.2);
    }
    if (4 * std::abs(kx) > dims.x || 4 * std::abs(ky) > dims.y) amplitude = 0;
    if (amplitude > 0) modes.push_back({kx, ky, phase, amplitude});
  }
  return modes;
}

// 2π · (k · i mod n) / n: the phase of k waves per period n at sample i, reduced exactly.
double Angle(int64_t k, int64_t i, int64_t n) {
  const int64_t r = ((k % n) * (i % n) % n + n) % n;
  return 2 * std::numbers::pi * static_cast<double>(r) / static_cast<double>(n);
}

}  // namespace

RmiInterface RmiInterface::Build(const Dims& dims, uint64_t seed, double tau, double mid, double amplitude,
                                 int threads) {
  const std::vector<Mode> modes = DrawModes(dims, seed, tau);
  const size_t count = modes.size();
  double variance = 0;
  for (const Mode& m : modes) variance += m.amplitude * m.amplitude / 2;
  // N = tanh(S / 1.5σ), with σ the standard deviation of the sum S (0 when no mode is resolved).
  const float inv_scale = variance > 0 ? static_cast<float>(1 / (1.5 * std::sqrt(variance))) : 0.0f;
  // Separable tables: sin(a + b) = sin a cos b + cos a sin b, with a along x and b along y.
  std::vector<float> sin_x(count * dims.x), cos_x(count * dims.x);
  for (size_t m = 0; m < count; ++m) {
    for (int64_t x = 0; x < dims.x; ++x) {
      const double a = Angle(modes[m].kx, x, dims.x);
      sin_x[m * dims.x + x] = static_cast<float>(std::sin(a));
      cos_x[m * dims.x + x] = static_cast<float>(std::cos(a));
    }
  }
  RmiInterface result;
  result.nx_ = dims.x;
  result.height_.resize(static_cast<size_t>(dims.SliceVoxels()));
  result.row_min_.resize(static_cast<size_t>(dims.y));
  result.row_max_.resize(static_cast<size_t>(dims.y));
  [[maybe_unused]] const Status status = ParallelFor(dims.y, 16, threads, [&](int64_t begin, int64_t end) {
    std::vector<float> sum(dims.x);
    for (int64_t y = begin; y < end; ++y) {
      std::fill(sum.begin(), sum.end(), 0.0f);
      for (size_t m = 0; m < count; ++m) {
        const double b = modes[m].phase + Angle(modes[m].ky, y, dims.y);
        const float cos_b = static_cast<float>(modes[m].amplitude * std::cos(b));
        const float sin_b = static_cast<float>(modes[m].amplitude * std::sin(b));
        const float* sx = &sin_x[m * dims.x];
        const float* cx = &cos_x[m * dims.x];
        for (int64_t x = 0; x < dims.x; ++x) sum[x] += sx[x] * cos_b + cx[x] * sin_b;
      }
      float* h = result.height_.data() + y * dims.x;
      float lo = INFINITY, hi = -INFINITY;
      for (int64_t x = 0; x < dims.x; ++x) {
        const float n = std::tanh(sum[x] * inv_scale);
        const float g = n >= 0 ? kSpikeReach * n * std::sqrt(n) : -kBubbleReach * std::pow(-n, 0.8f);
        h[x] = static_cast<float>(mid + amplitude * g);
        lo = std::min(lo, h[x]);
        hi = std::max(hi, h[x]);
      }
      result.row_min_[static_cast<size_t>(y)] = lo;
      result.row_max_[static_cast<size_t>(y)] = hi;
    }
    return Status::Ok();
  });
  assert(status.ok());  // the row function never fails
  return result;
}

}  // namespace voxstore::procedural
