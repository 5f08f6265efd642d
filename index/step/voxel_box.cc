// ParseVoxelBox (voxstore/store.h): the --box syntax of `extract` and of the API's callers.
#include <algorithm>
#include <charconv>
#include <string_view>

#include "voxstore/store.h"

namespace voxstore {
namespace {

bool ParseCorner(std::string_view text, std::array<int64_t, 3>* out) {
  for (int i = 0; i < 3; ++i) {
    const size_t comma = i < 2 ? text.find(',') : text.size();
    if (comma == std::string_view::npos) return false;
    const std::string_view part = text.substr(0, comma);
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), (*out)[i]);
    if (ec != std::errc() || end != part.data() + part.size() || part.empty()) return false;
    text.remove_prefix(std::min(text.size(), comma + 1));
  }
  return true;
}

}  // namespace

Result<VoxelBox> ParseVoxelBox(const std::string& text) {
  VoxelBox box;
  const size_t colon = text.find(':');
  if (colon == std::string::npos || !ParseCorner(std::string_view(text).substr(0, colon), &box.lo) ||
      !ParseCorner(std::string_view(text).substr(colon + 1), &box.hi)) {
    return Status::InvalidArgument("--box '" + text + "': expected x0,y0,z0:x1,y1,z1 (x1, y1, z1 excluded)");
  }
  return box;
}

}  // namespace voxstore
