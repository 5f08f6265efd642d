#include "storage/sources/rescaled_source.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

namespace voxstore {
namespace {

double EffectiveSlope(double slope) { return std::isfinite(slope) && slope != 0 ? slope : 1.0; }

bool IsInteger(double v) { return std::isfinite(v) && v == std::nearbyint(v); }

// The stored values' range [lo, hi]: the type's, or that of `bits` bits when 0 < bits < its width.
void TypeRange(ScalarType type, int bits, double* lo, double* hi) {
  const int width = static_cast<int>(ScalarSize(type)) * 8;
  if (type != ScalarType::kFloat32 && bits > 0 && bits < width) {
    const double span = std::ldexp(1.0, bits);
    const bool is_signed = type == ScalarType::kInt16;
    *lo = is_signed ? -span / 2 : 0;
    *hi = is_signed ? span / 2 - 1 : span - 1;
    return;
  }
  switch (type) {
    case ScalarType::kUint8:
      *lo = 0, *hi = 255;
      return;
    case ScalarType::kUint16:
      *lo = 0, *hi = 65535;
      return;
    case ScalarType::kInt16:
      *lo = -32768, *hi = 32767;
      return;
    case ScalarType::kFloat32:
      *lo = -std::numeric_limits<double>::infinity(), *hi = std::numeric_limits<double>::infinity();
      return;
  }
}

template <typename In, typename Out>
void Map(const void* in, void* out, size_t count, double slope, double intercept) {
  const In* src = static_cast<const In*>(in);
  Out* dst = static_cast<Out*>(out);
  for (size_t i = 0; i < count; ++i) {
    const double v = slope * static_cast<double>(src[i]) + intercept;
    if constexpr (std::is_integral_v<Out>) {
      constexpr double kLo = std::numeric_limits<Out>::min(), kHi = std::numeric_limits<Out>::max();
      dst[i] = static_cast<Out>(std::lround(std::clamp(v, kLo, kHi)));
    } else {
      dst[i] = static_cast<Out>(v);
    }
  }
}

template <typename Out>
void MapFrom(ScalarType in_type, const void* in, void* out, size_t count, double slope, double intercept) {
  switch (in_type) {
    case ScalarType::kUint8:
      return Map<uint8_t, Out>(in, out, count, slope, intercept);
    case ScalarType::kUint16:
      return Map<uint16_t, Out>(in, out, count, slope, intercept);
    case ScalarType::kInt16:
      return Map<int16_t, Out>(in, out, count, slope, intercept);
    case ScalarType::kFloat32:
      return Map<float, Out>(in, out, count, slope, intercept);
  }
}

class RescaledSource final : public VolumeSource {
 public:
  RescaledSource(std::unique_ptr<VolumeSource> stored, double slope, double intercept,
                 std::string description, int stored_bits)
      : stored_(std::move(stored)),
        info_(stored_->info()),
        slope_(EffectiveSlope(slope)),
        intercept_(intercept),
        description_(std::move(description)) {
    info_.type = RescaledType(stored_->info().type, slope, intercept, stored_bits);
    info_.rescale = ValueRescale{slope_, intercept_};
  }

  const VolumeInfo& info() const override { return info_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    const ScalarType in_type = stored_->info().type;
    const size_t count = static_cast<size_t>(z_count * info_.dims.SliceVoxels());
    void* in = out;
    if (ScalarSize(in_type) != ScalarSize(info_.type)) {
      buffer_.resize(count * ScalarSize(in_type));
      in = buffer_.data();
    }
    VOXSTORE_RETURN_IF_ERROR(stored_->ReadSlices(z_begin, z_count, in));
    // Same width (16-bit integers to int16, float32 to float32): in place, each value read before
    // it is written.
    switch (info_.type) {
      case ScalarType::kInt16:
        MapFrom<int16_t>(in_type, in, out, count, slope_, intercept_);
        break;
      case ScalarType::kFloat32:
        MapFrom<float>(in_type, in, out, count, slope_, intercept_);
        break;
      case ScalarType::kUint8:
        MapFrom<uint8_t>(in_type, in, out, count, slope_, intercept_);
        break;
      case ScalarType::kUint16:
        MapFrom<uint16_t>(in_type, in, out, count, slope_, intercept_);
        break;
    }
    return Status::Ok();
  }

  std::string Describe() const override { return description_; }

 private:
  std::unique_ptr<VolumeSource> stored_;
  VolumeInfo info_;
  double slope_, intercept_;
  std::string description_;
  std::vector<char> buffer_;  // the stored samples of one slab
};

}  // namespace

bool IsRescaling(double slope, double intercept) {
  return EffectiveSlope(slope) != 1.0 || (std::isfinite(intercept) && intercept != 0);
}

ScalarType RescaledType(ScalarType stored, double slope, double intercept, int stored_bits) {
  if (!IsRescaling(slope, intercept)) return stored;
  slope = EffectiveSlope(slope);
  if (stored == ScalarType::kFloat32 || !IsInteger(slope) || !IsInteger(intercept))
    return ScalarType::kFloat32;
  double lo = 0, hi = 0;
  TypeRange(stored, stored_bits, &lo, &hi);
  const double a = slope * lo + intercept, b = slope * hi + intercept;
  const double lo_out = std::min(a, b), hi_out = std::max(a, b);
  if (lo_out >= -32768 && hi_out <= 32767) return ScalarType::kInt16;
  if (lo_out >= 0 && hi_out <= 65535) return ScalarType::kUint16;
  return ScalarType::kFloat32;
}

std::unique_ptr<VolumeSource> NewRescaledSource(std::unique_ptr<VolumeSource> stored, double slope,
                                                double intercept, std::string description, int stored_bits) {
  return std::make_unique<RescaledSource>(std::move(stored), slope,
                                          std::isfinite(intercept) ? intercept : 0.0, std::move(description),
                                          stored_bits);
}

}  // namespace voxstore
