#include "voxstore/volume_info.h"

#include <charconv>
#include <limits>
#include <vector>

namespace voxstore {

std::array<double, 12> VoxelToWorld(const VolumeInfo& info) {
  if (info.world) return info.world->voxel_to_world;
  const auto& s = info.spacing;
  return {s[0], 0, 0, 0, 0, s[1], 0, 0, 0, 0, s[2], 0};
}

std::string DimsToString(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

Status ValidateDims(const Dims& d, const std::string& what) {
  if (d.x < 2 || d.y < 2 || d.z < 2) {
    return Status::InvalidArgument(what + ": dimensions " + DimsToString(d) + " must each be at least 2");
  }
  const int64_t kMax = std::numeric_limits<int64_t>::max() / 8;
  if (d.x > kMax / d.y || d.x * d.y > kMax / d.z) {
    return Status::InvalidArgument(what + ": dimensions " + DimsToString(d) + " are too large");
  }
  return Status::Ok();
}

Result<Dims> ParseDims(const std::string& text) {
  std::vector<int64_t> parts;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  while (p < end) {
    int64_t v = 0;
    auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || next == p) break;
    parts.push_back(v);
    p = next;
    if (p < end && (*p == ',' || *p == 'x')) ++p; else break;
  }
  if (p != end || parts.size() != 3) {
    return Status::InvalidArgument("dims '" + text + "': expected X,Y,Z (three integers)");
  }
  Dims d{parts[0], parts[1], parts[2]};
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(d, "dims '" + text + "'"));
  return d;
}

}  // namespace voxstore
