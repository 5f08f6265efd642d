#include "storage/procedural/procedural_source.h"

#include <algorithm>
#include <cmath>

#include "storage/procedural/procedural_kinds.h"

namespace voxstore {
namespace procedural {

VolumeInfo SpecInfo(const ProceduralSpec& spec) {
  VolumeInfo info;
  info.dims = spec.dims;
  info.type = spec.type;
  return info;
}

std::string SpecDescription(const ProceduralSpec& spec) {
  return "procedural " + spec.kind + " " + DimsToString(spec.dims) + " " +
         std::string(ScalarTypeName(spec.type)) + " seed " + std::to_string(spec.seed) + " timestep " +
         std::to_string(spec.timestep) + " of " + std::to_string(spec.timesteps);
}

}  // namespace procedural

const std::vector<std::string>& ProceduralKinds() {
  static const std::vector<std::string> kinds = {"rmi", "sphere", "marschner-lobb", "noise"};
  return kinds;
}

Result<std::unique_ptr<VolumeSource>> MakeProceduralSource(const ProceduralSpec& spec) {
  const std::string what = "procedural " + spec.kind;
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(spec.dims, what));
  if (spec.timesteps < 1) {
    return Status::InvalidArgument(what + ": timesteps " + std::to_string(spec.timesteps) +
                                   " must be at least 1");
  }
  if (spec.timestep < 0 || spec.timestep >= spec.timesteps) {
    return Status::InvalidArgument(what + ": timestep " + std::to_string(spec.timestep) + " outside [0, " +
                                   std::to_string(spec.timesteps) + ")");
  }
  if (spec.threads < 0) {
    return Status::InvalidArgument(what + ": threads " + std::to_string(spec.threads) + " must be >= 0");
  }
  if (spec.kind == "rmi") return procedural::NewRmiSource(spec);
  if (spec.kind == "sphere") return procedural::NewSphereSource(spec);
  if (spec.kind == "marschner-lobb") return procedural::NewMarschnerLobbSource(spec);
  if (spec.kind == "noise") return procedural::NewNoiseSource(spec);
  std::string expected;
  for (const std::string& k : ProceduralKinds()) expected += (expected.empty() ? "" : ", ") + k;
  return Status::InvalidArgument("procedural kind '" + spec.kind + "': expected one of " + expected);
}

double SphereIsoRadius(const Dims& dims, ScalarType type, double iso) {
  const double cx = (dims.x - 1) / 2.0, cy = (dims.y - 1) / 2.0, cz = (dims.z - 1) / 2.0;
  const double radius = std::sqrt(cx * cx + cy * cy + cz * cz);
  const bool is_float = type == ScalarType::kFloat32;
  const double lo = is_float ? 0.0 : ScalarTypeLowest(type), hi = is_float ? 1.0 : ScalarTypeMax(type);
  return radius * (1 - (iso - lo) / (hi - lo));
}

}  // namespace voxstore
