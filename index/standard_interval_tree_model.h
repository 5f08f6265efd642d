// Size model of the standard binary interval tree (dissertation §4.2.1, §4.2.3), so that `info`
// can set the compact index's size beside the structure it replaces (Table 4.1).
//
// The model tree is built over the N DISTINCT (vmin, vmax) pairs of the metacells (Table 4.1's N;
// each pair points to the list of its metacells on disk) with the same recursive lower-median split
// as the compact tree (index/span_space_partition.h). Each node stores its split value and two
// sorted copies of its intervals (by increasing vmin and by decreasing vmax). Field sizes, with
// t = ScalarSize(type):
//   node:     t (split value) + 1 (child flags) + 4 (uint32 interval count) = t + 5 bytes,
//             the same node header as the compact tree's serialized node;
//   interval: 2t (vmin, vmax) + pointer_bytes, stored twice (once per list).
// Total: nodes·(t + 5) + 2·N·(2t + pointer_bytes). The default pointer is 4 bytes, the width of the
// compact tree's per-brick record count, so both indexes pay the same for pointing at the data (as
// §4.2.3 assumes); with it the model gives Table 4.1's standard sizes (RMI: N = 18,970 one-byte
// intervals → 2·18,970·6 B ≈ 222.3 KiB). Pass 8 to model 64-bit file offsets.
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "voxstore/scalar_type.h"
#include "storage/metacell/metacell_grid.h"

namespace voxstore::index {

inline constexpr size_t kStandardTreePointerBytes = 4;

struct StandardIntervalTreeSize {
  uint64_t nodes = 0;
  uint64_t distinct_intervals = 0;  // N
  uint64_t bytes = 0;
};

// nodes·(t + 5) + 2·distinct_intervals·(2t + pointer_bytes).
uint64_t StandardIntervalTreeBytes(uint64_t nodes, uint64_t distinct_intervals, ScalarType type,
                                   size_t pointer_bytes = kStandardTreePointerBytes);

// Builds the model tree over the distinct pairs of `intervals` and returns its size.
// REQUIRES: vmin <= vmax and no NaN endpoint.
StandardIntervalTreeSize ModelStandardIntervalTree(const std::vector<MetacellInterval>& intervals, ScalarType type,
                                                   size_t pointer_bytes = kStandardTreePointerBytes);

}  // namespace voxstore::index
