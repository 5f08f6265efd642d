// ScalarType: the sample types a volume may hold, and dispatch from a runtime type to a template.
//
// Values are little-endian in every file voxstore writes. The enum values are stored on disk
// (catalog, store headers): never renumber.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "voxstore/status.h"

namespace voxstore {

enum class ScalarType : uint8_t {  // stored on disk; never renumber
  kUint8 = 1,
  kUint16 = 2,
  kInt16 = 3,
  kFloat32 = 4,
};

// Byte order of the samples in a file (raw files, slice stacks); voxstore writes little-endian.
enum class Endian { kLittle, kBig };

// Size in bytes of one sample (inline: per-sample loops call it).
constexpr size_t ScalarSize(ScalarType type) {
  return type == ScalarType::kUint8 ? 1 : type == ScalarType::kFloat32 ? 4 : 2;
}
// "uint8", "uint16", "int16", "float32".
std::string_view ScalarTypeName(ScalarType type);
// Parses the names above; nullopt for anything else.
std::optional<ScalarType> ParseScalarType(std::string_view name);
// Smallest and largest representable value, as double (float32: ±FLT_MAX).
double ScalarTypeLowest(ScalarType type);
double ScalarTypeMax(ScalarType type);
// Checks that an isovalue λ is finite and inside the range of `type` (one-line error naming it
// otherwise: "isovalue 300: outside the range of uint8 (0..255)").
Status ValidateIsovalue(double iso, ScalarType type);

template <typename T> struct ScalarTypeOf;
template <> struct ScalarTypeOf<uint8_t> { static constexpr ScalarType value = ScalarType::kUint8; };
template <> struct ScalarTypeOf<uint16_t> { static constexpr ScalarType value = ScalarType::kUint16; };
template <> struct ScalarTypeOf<int16_t> { static constexpr ScalarType value = ScalarType::kInt16; };
template <> struct ScalarTypeOf<float> { static constexpr ScalarType value = ScalarType::kFloat32; };

// Calls fn.template operator()<T>() with T the C++ type of `type`, returning its result:
//   VisitScalarType(type, [&]<typename T>() { return Work<T>(...); });
template <typename Fn>
decltype(auto) VisitScalarType(ScalarType type, Fn&& fn) {
  switch (type) {
    case ScalarType::kUint8: return fn.template operator()<uint8_t>();
    case ScalarType::kUint16: return fn.template operator()<uint16_t>();
    case ScalarType::kInt16: return fn.template operator()<int16_t>();
    case ScalarType::kFloat32: break;
  }
  return fn.template operator()<float>();
}

}  // namespace voxstore
