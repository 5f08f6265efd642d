// ValueRange: the (min, max) of the samples under a spatial node (BONO node, octree node, block).
// float holds every sample of every ScalarType exactly. An empty range (no samples) is never active.
// Thread safety: plain value type.
#pragma once

#include <algorithm>
#include <limits>

#include "storage/base/endian.h"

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

// On-disk form of a range of samples of type T (spatial index files): vmin then vmax as
// little-endian T, an empty range as (largest, lowest). Exact for ranges of T's values.
template <typename T>
void StoreRangeLE(const ValueRange& r, char* p) {
  const bool empty = r.vmin > r.vmax;
  StoreLE<T>(p, empty ? std::numeric_limits<T>::max() : static_cast<T>(r.vmin));
  StoreLE<T>(p + sizeof(T), empty ? std::numeric_limits<T>::lowest() : static_cast<T>(r.vmax));
}
template <typename T>
ValueRange LoadRangeLE(const char* p) {
  const T lo = LoadLE<T>(p), hi = LoadLE<T>(p + sizeof(T));
  return lo <= hi ? ValueRange{static_cast<float>(lo), static_cast<float>(hi)} : ValueRange{};
}

}  // namespace voxstore::index
