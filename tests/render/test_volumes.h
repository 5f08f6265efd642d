// Small synthetic volumes for the block, spatial-index and renderer tests: an in-memory
// VolumeSource over a vector, and analytic fields (sphere distance, smooth sums of sines).
#pragma once

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "voxstore/volume_source.h"

namespace voxstore::testing {

// A VolumeSource over samples held in memory (x fastest).
template <typename T>
class ArrayVolumeSource final : public VolumeSource {
 public:
  ArrayVolumeSource(Dims dims, std::vector<T> values) : values_(std::move(values)) {
    info_.dims = dims;
    info_.type = ScalarTypeOf<T>::value;
  }
  const VolumeInfo& info() const override { return info_; }
  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    ++reads_;
    slices_read_ += z_count;
    const int64_t n = info_.dims.SliceVoxels();
    std::memcpy(out, values_.data() + z_begin * n, static_cast<size_t>(z_count * n) * sizeof(T));
    return Status::Ok();
  }
  std::string Describe() const override { return "array volume " + DimsToString(info_.dims); }
  const std::vector<T>& values() const { return values_; }
  T At(int64_t x, int64_t y, int64_t z) const {
    return values_[static_cast<size_t>(x + info_.dims.x * (y + info_.dims.y * z))];
  }
  int64_t slices_read() const { return slices_read_; }

 private:
  VolumeInfo info_;
  std::vector<T> values_;
  int64_t reads_ = 0, slices_read_ = 0;
};

// f(x, y, z) sampled at every vertex.
template <typename T, typename Fn>
std::vector<T> SampleField(Dims d, Fn&& f) {
  std::vector<T> v(static_cast<size_t>(d.Voxels()));
  size_t n = 0;
  for (int64_t z = 0; z < d.z; ++z)
    for (int64_t y = 0; y < d.y; ++y)
      for (int64_t x = 0; x < d.x; ++x) v[n++] = static_cast<T>(f(double(x), double(y), double(z)));
  return v;
}

// Distance from (cx, cy, cz), as float: the isosurface at λ is the sphere of radius λ.
inline std::vector<float> SphereDistance(Dims d, double cx, double cy, double cz) {
  return SampleField<float>(d, [&](double x, double y, double z) {
    return std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
  });
}

// A smooth, many-surfaced uint8 field in [0, 255] (sum of sines), constant (0) in a slab of
// slices z < zero_slices so that constant blocks appear.
inline std::vector<uint8_t> WavyField(Dims d, int zero_slices = 0) {
  return SampleField<uint8_t>(d, [&](double x, double y, double z) {
    if (z < zero_slices) return 0.0;
    const double s = std::sin(x * 0.31) + std::sin(y * 0.23 + 1.0) + std::sin(z * 0.27 + 2.0) +
                     0.5 * std::sin((x + y - z) * 0.11);
    return std::round(127.5 + 36.0 * s);
  });
}

}  // namespace voxstore::testing
