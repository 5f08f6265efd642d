// Hashing and value noise for the procedural generators (internal to storage/procedural).
//
// Everything here is a pure function of its arguments: no global state, no std::random
// distributions (whose algorithms differ between standard libraries), so generated volumes are
// the same bytes on every platform, thread count and slab size.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace voxstore::procedural {

// The SplitMix64 finalizer: a bijective, well-mixed 64-bit hash.
inline uint64_t Mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A hash of the integer lattice point (i, j, k) under `seed`.
inline uint64_t HashPoint(uint64_t seed, int64_t i, int64_t j, int64_t k) {
  return Mix64(seed ^ (static_cast<uint64_t>(i) * 0xD6E8FEB86659FD93ull) ^
               (static_cast<uint64_t>(j) * 0xA0761D6478BD642Full) ^
               (static_cast<uint64_t>(k) * 0xE7037ED1A0B428DBull));
}

// The top 24 bits of a hash as a float in [0, 1).
inline float HashToUnit(uint64_t h) { return static_cast<float>(h >> 40) * (1.0f / 16777216.0f); }

// A deterministic stream of pseudo-random numbers (SplitMix64), for drawing generator parameters.
class SplitMix {
 public:
  explicit SplitMix(uint64_t seed) : state_(seed) {}
  uint64_t Next() { return Mix64(state_++ * 0x9E3779B97F4A7C15ull); }
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  uint64_t state_;
};

// Quintic fade 6t^5 − 15t^4 + 10t^3: C2-smooth interpolation weight on [0, 1].
inline float Fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

// Value noise: a value in [−1, 1) at every lattice point (HashPoint), interpolated with Fade-
// weighted trilinear interpolation, evaluated along rows of voxels. A row samples the noise at
// (x0 + i·dx, y, z) for i = 0 .. n − 1; the x half of that work (which lattice cell each voxel
// falls in, and its fade weight) is the same for every row, so it is planned once here and the
// inner loop runs cell by cell over contiguous voxels.
// Thread safety: immutable after construction; AddRow() may be called concurrently.
class ValueNoiseRows {
 public:
  // REQUIRES: dx > 0, n >= 1.
  ValueNoiseRows(double x0, double dx, int64_t n);

  // Adds weight · noise(x0 + i·dx, y, z) to out[i] for i in [begin, end) (REQUIRES:
  // 0 <= begin < end <= n). `corners` is scratch space the caller may reuse between calls.
  void AddRow(uint64_t seed, double y, double z, float weight, int64_t begin, int64_t end, float* out,
              std::vector<float>* corners) const;

 private:
  int64_t first_cell_;               // lattice x index of the cell holding voxel 0
  std::vector<int64_t> cell_begin_;  // first voxel of cell first_cell_ + c; one extra entry = n
  std::vector<uint32_t> cell_;       // cell of each voxel, relative to first_cell_
  std::vector<float> fade_;          // Fade(fractional lattice x) per voxel
};

}  // namespace voxstore::procedural
