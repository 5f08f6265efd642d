#include "voxstore/scalar_type.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace voxstore {

std::string_view ScalarTypeName(ScalarType type) {
  switch (type) {
    case ScalarType::kUint8: return "uint8";
    case ScalarType::kUint16: return "uint16";
    case ScalarType::kInt16: return "int16";
    case ScalarType::kFloat32: return "float32";
  }
  return "unknown";
}

std::optional<ScalarType> ParseScalarType(std::string_view name) {
  for (ScalarType t : {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16, ScalarType::kFloat32}) {
    if (name == ScalarTypeName(t)) return t;
  }
  return std::nullopt;
}

double ScalarTypeLowest(ScalarType type) {
  return VisitScalarType(type, []<typename T>() { return static_cast<double>(std::numeric_limits<T>::lowest()); });
}

double ScalarTypeMax(ScalarType type) {
  return VisitScalarType(type, []<typename T>() { return static_cast<double>(std::numeric_limits<T>::max()); });
}

Status ValidateIsovalue(double iso, ScalarType type) {
  if (std::isnan(iso) || !std::isfinite(iso))
    return Status::InvalidArgument("isovalue " + std::to_string(iso) + ": expected a finite number");
  const double lo = ScalarTypeLowest(type), hi = ScalarTypeMax(type);
  if (iso < lo || iso > hi) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "isovalue %g: outside the range of %s (%g..%g)", iso,
                  std::string(ScalarTypeName(type)).c_str(), lo, hi);
    return Status::InvalidArgument(buf);
  }
  return Status::Ok();
}

}  // namespace voxstore
