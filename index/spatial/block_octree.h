// BlockOctree: the min/max octree inside one block (dissertation §5.2.1): a complete octree over
// the block's b × b × b cells whose leaves are 2 × 2 × 2 cells.
//
// Level 0 is the whole block; level l has 8^l nodes, node (x, y, z) covering the cells
// [x·s, x·s + s) × … with s = b >> l; the leaf level is log2(b) − 1. A node's range is over the
// vertices of its *real* cells only (cells inside the volume, BlockGrid::CellExtent), so nodes of
// a partial block that lie beyond the volume are empty and never active.
// Built from a block's samples at ingest (stored in the spatial index file, spatial_index_file.h)
// or when a block of a store without that file is paged in; plain value type, thread-safe to read.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

#include "index/spatial/value_range.h"
#include "voxstore/scalar_type.h"

namespace voxstore::index {

class BlockOctree {
 public:
  static constexpr int kMaxNodes = 1 + 8 + 64;  // b = 8

  BlockOctree() = default;
  // values: the block's (b+1)^3 vertex samples, x fastest; cells: its real cells per axis (<= b).
  // REQUIRES: b is 4 or 8.
  static BlockOctree Build(const float* values, int b, std::array<int, 3> cells);
  // The octree with nodes() == `nodes` (level 0 first, then each level x fastest).
  // REQUIRES: b is 4 or 8, nodes.size() == NodeCount(b).
  static BlockOctree FromNodes(int b, std::span<const ValueRange> nodes);

  int b() const { return b_; }
  int leaf_level() const { return b_ == 4 ? 1 : 2; }
  const ValueRange& node(int level, int x, int y, int z) const {
    const int n = 1 << level;
    return nodes_[LevelOffset(level) + x + n * (y + n * z)];
  }
  // All NodeCount(b()) nodes, level 0 first, then each level x fastest.
  std::span<const ValueRange> nodes() const { return {nodes_.data(), static_cast<size_t>(NodeCount(b_))}; }
  bool operator==(const BlockOctree& o) const {
    return b_ == o.b_ && std::equal(nodes().begin(), nodes().end(), o.nodes().begin());
  }

  // Nodes of one block's octree: 9 for b = 4, 73 for b = 8.
  static int NodeCount(int b) { return b == 4 ? 9 : kMaxNodes; }
  // Table 5.3: bytes of one block's octree stored with (min, max) as samples of `type`.
  static size_t SerializedBytes(int b, ScalarType type) {
    return static_cast<size_t>(NodeCount(b)) * 2 * ScalarSize(type);
  }

 private:
  static int LevelOffset(int level) { return level == 0 ? 0 : level == 1 ? 1 : 9; }

  int b_ = 8;
  std::array<ValueRange, kMaxNodes> nodes_{};
};

}  // namespace voxstore::index
