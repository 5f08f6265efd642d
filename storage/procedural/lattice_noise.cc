#include "storage/procedural/lattice_noise.h"

#include <algorithm>

namespace voxstore::procedural {
namespace {

float SignedValue(uint64_t seed, int64_t i, int64_t j, int64_t k) {
  return HashToUnit(HashPoint(seed, i, j, k)) * 2.0f - 1.0f;
}

}  // namespace

ValueNoiseRows::ValueNoiseRows(double x0, double dx, int64_t n)
    : cell_(static_cast<size_t>(n)), fade_(static_cast<size_t>(n)) {
  first_cell_ = static_cast<int64_t>(std::floor(x0));
  for (int64_t i = 0; i < n; ++i) {
    const double lx = x0 + static_cast<double>(i) * dx;
    const double cell = std::floor(lx);
    const size_t c = static_cast<size_t>(static_cast<int64_t>(cell) - first_cell_);
    while (cell_begin_.size() <= c) cell_begin_.push_back(i);
    cell_[static_cast<size_t>(i)] = static_cast<uint32_t>(c);
    fade_[static_cast<size_t>(i)] = Fade(static_cast<float>(lx - cell));
  }
  cell_begin_.push_back(n);
}

void ValueNoiseRows::AddRow(uint64_t seed, double y, double z, float weight, int64_t begin, int64_t end,
                            float* out, std::vector<float>* corners) const {
  const double fy = std::floor(y), fz = std::floor(z);
  const int64_t j = static_cast<int64_t>(fy), k = static_cast<int64_t>(fz);
  const float ty = Fade(static_cast<float>(y - fy)), tz = Fade(static_cast<float>(z - fz));
  // The row stays in one (j, k) lattice column: interpolate in y and z once per lattice x.
  const size_t c_first = cell_[static_cast<size_t>(begin)], c_last = cell_[static_cast<size_t>(end - 1)];
  corners->resize(c_last - c_first + 2);
  float* v = corners->data();
  for (size_t c = c_first; c <= c_last + 1; ++c) {
    const int64_t i = first_cell_ + static_cast<int64_t>(c);
    const float a = SignedValue(seed, i, j, k), b = SignedValue(seed, i, j + 1, k);
    const float e = SignedValue(seed, i, j, k + 1), f = SignedValue(seed, i, j + 1, k + 1);
    const float near = a + (b - a) * ty, far = e + (f - e) * ty;
    v[c - c_first] = weight * (near + (far - near) * tz);
  }
  const float* fade = fade_.data();
  for (size_t c = c_first; c <= c_last; ++c) {
    const float base = v[c - c_first], slope = v[c - c_first + 1] - base;
    const int64_t x_end = std::min(cell_begin_[c + 1], end);
    for (int64_t x = std::max(cell_begin_[c], begin); x < x_end; ++x) out[x] += base + slope * fade[x];
  }
}

}  // namespace voxstore::procedural
