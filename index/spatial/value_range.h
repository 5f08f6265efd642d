// ValueRange: the (min, max) of the samples under a spatial node (BONO node, octree node, block).
// float holds every sample of every ScalarType exactly. An empty range (no samples) is never active.
// Thread safety: plain value type.
#pragma once

#include <algorithm>
#include <limits>

namespace voxstore::index {

struct ValueRange {
  float vmin = std::numeric_limits<float>::infinity();
  float vmax = -std::numeric_limits<float>::infinity();

  // DESIGN.md: a node is active for isovalue λ when vmin < λ <= vmax.
  bool Active(double iso) const { return vmin < iso && iso <= vmax; }
  void Extend(float v) {
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  void Extend(const ValueRange& r) {
    vmin = std::min(vmin, r.vmin);
    vmax = std::max(vmax, r.vmax);
  }
  bool operator==(const ValueRange&) const = default;
};

}  // namespace voxstore::index
