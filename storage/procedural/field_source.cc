#include "storage/procedural/field_source.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "storage/base/parallel.h"

namespace voxstore::procedural {

template <typename T>
void QuantizeUnitRow(const float* u, int64_t n, T* out) {
  if constexpr (std::is_floating_point_v<T>) {
    for (int64_t i = 0; i < n; ++i) out[i] = std::clamp(u[i], 0.0f, 1.0f);
  } else {
    constexpr int32_t kLo = std::numeric_limits<T>::lowest();
    constexpr float kSpan = static_cast<float>(std::numeric_limits<T>::max()) - static_cast<float>(kLo);
    for (int64_t i = 0; i < n; ++i) {
      // u is clamped, so the rounded offset lies in [0, kSpan] and truncation rounds half up.
      const int32_t offset = static_cast<int32_t>(std::clamp(u[i], 0.0f, 1.0f) * kSpan + 0.5f);
      out[i] = static_cast<T>(kLo + offset);
    }
  }
}

template void QuantizeUnitRow<uint8_t>(const float*, int64_t, uint8_t*);
template void QuantizeUnitRow<uint16_t>(const float*, int64_t, uint16_t*);
template void QuantizeUnitRow<int16_t>(const float*, int64_t, int16_t*);
template void QuantizeUnitRow<float>(const float*, int64_t, float*);

FieldSource::FieldSource(VolumeInfo info, int threads, std::string description)
    : info_(info), threads_(threads), description_(std::move(description)) {}

Status FieldSource::ReadSlices(int64_t z_begin, int64_t z_count, void* out) {
  const Dims& d = info_.dims;
  if (z_begin < 0 || z_count < 0 || z_begin + z_count > d.z) {
    return Status::InvalidArgument(description_ + ": slices [" + std::to_string(z_begin) + ", " +
                                   std::to_string(z_begin + z_count) + ") outside [0, " +
                                   std::to_string(d.z) + ")");
  }
  const int64_t row_bytes = d.x * static_cast<int64_t>(ScalarSize(info_.type));
  // About 64 K samples per work item: enough to amortize the hand-out, small enough to balance.
  const int64_t grain = std::max<int64_t>(1, (int64_t{1} << 16) / d.x);
  return ParallelFor(z_count * d.y, grain, threads_, [&](int64_t begin, int64_t end) {
    std::vector<float> row(d.x);
    for (int64_t r = begin; r < end; ++r) {
      FillRow(r % d.y, z_begin + r / d.y, row.data());
      void* dst = static_cast<char*>(out) + r * row_bytes;
      VisitScalarType(info_.type,
                      [&]<typename T>() { QuantizeUnitRow(row.data(), d.x, static_cast<T*>(dst)); });
    }
    return Status::Ok();
  });
}

}  // namespace voxstore::procedural
