// BonoTree: the branch-on-need octree over the block grid, with the (min, max) of the samples under
// each node (dissertation §5.2.1; Wilhelms & Van Gelder's BONO).
//
// The tree is the octree of the grid padded to 2^L blocks per axis, with every node that would
// cover no block left out: a node at `level` l with origin o covers the blocks [o, o + 2^l) ∩ grid
// per axis; its octant c (bit 0 x, bit 1 y, bit 2 z) starts at o + bit·2^(l−1) and exists when that
// origin lies inside the grid. Leaves (level 0) are single blocks. Node origins are not stored:
// traversals derive them from the root (origin 0, level root_level()) through ChildOrigin().
// Children of a node are contiguous in nodes(), in octant order.
// Immutable after Build/Parse. Thread safety: const methods are safe to call concurrently.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "index/spatial/value_range.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"

namespace voxstore::index {

class BonoTree {
 public:
  struct Node {
    ValueRange range;
    uint32_t first = 0;      // inner node: index of the first child; leaf: the block ID
    uint8_t child_mask = 0;  // bit c set when octant c exists; 0 for a leaf
    uint8_t level = 0;       // the node spans 2^level blocks per axis (clipped to the grid)
    bool leaf() const { return child_mask == 0; }
  };

  BonoTree() = default;
  // Builds the tree over a grid of `counts` blocks; block_ranges[id] is block id's range, with
  // id = i + gx·(j + gy·k). REQUIRES: block_ranges.size() == counts.Voxels() > 0.
  static BonoTree Build(Dims counts, std::span<const ValueRange> block_ranges);

  const Dims& counts() const { return counts_; }
  int root_level() const { return root_level_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const Node& root() const { return nodes_[0]; }
  // Index in nodes() of octant `c` of inner node `n`. REQUIRES: n.child_mask has bit c.
  uint32_t Child(const Node& n, int c) const {
    return n.first + static_cast<uint32_t>(__builtin_popcount(n.child_mask & ((1u << c) - 1)));
  }
  static std::array<int64_t, 3> ChildOrigin(const std::array<int64_t, 3>& origin, int level, int c) {
    const int64_t half = int64_t{1} << (level - 1);
    return {origin[0] + (c & 1) * half, origin[1] + ((c >> 1) & 1) * half, origin[2] + ((c >> 2) & 1) * half};
  }

  // Table 5.3: bytes of Serialize(type)'s output: a 48-byte header, each node's (min, max) as two
  // samples of `type` (StoreRangeLE) in nodes() order, a checksum. The structure is not stored:
  // it follows from the block counts (Build).
  size_t SerializedBytes(ScalarType type) const;
  // REQUIRES: every range holds values of `type` (true of a tree over a volume of that type).
  std::string Serialize(ScalarType type) const;
  // Parses Serialize()'s output, checking magic, checksum and size; errors name `what`.
  static Result<BonoTree> Parse(std::string_view bytes, const std::string& what);

 private:
  void BuildNode(std::span<const ValueRange> ranges, uint32_t self, std::array<int64_t, 3> origin, int level);

  Dims counts_;
  int root_level_ = 0;
  std::vector<Node> nodes_;
};

}  // namespace voxstore::index
