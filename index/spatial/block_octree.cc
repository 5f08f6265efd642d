#include "index/spatial/block_octree.h"

#include <algorithm>
#include <cassert>

namespace voxstore::index {

BlockOctree BlockOctree::Build(const float* values, int b, std::array<int, 3> cells) {
  assert(b == 4 || b == 8);
  BlockOctree tree;
  tree.b_ = b;
  const int side = b + 1;
  const int leaf = tree.leaf_level();
  const int n = 1 << leaf;  // leaves per axis
  // Leaves: the vertices of the real cells among their 2 x 2 x 2 cells.
  for (int lz = 0; lz < n; ++lz)
    for (int ly = 0; ly < n; ++ly)
      for (int lx = 0; lx < n; ++lx) {
        ValueRange r;
        const int x0 = 2 * lx, y0 = 2 * ly, z0 = 2 * lz;
        if (x0 < cells[0] && y0 < cells[1] && z0 < cells[2]) {
          const int x1 = std::min(x0 + 2, cells[0]), y1 = std::min(y0 + 2, cells[1]), z1 = std::min(z0 + 2, cells[2]);
          for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
              for (int x = x0; x <= x1; ++x) r.Extend(values[x + side * (y + side * z)]);
        }
        tree.nodes_[LevelOffset(leaf) + lx + n * (ly + n * lz)] = r;
      }
  // Inner levels: the union of the eight children.
  for (int level = leaf - 1; level >= 0; --level) {
    const int m = 1 << level;
    for (int z = 0; z < m; ++z)
      for (int y = 0; y < m; ++y)
        for (int x = 0; x < m; ++x) {
          ValueRange r;
          for (int c = 0; c < 8; ++c) r.Extend(tree.node(level + 1, 2 * x + (c & 1), 2 * y + ((c >> 1) & 1), 2 * z + (c >> 2)));
          tree.nodes_[LevelOffset(level) + x + m * (y + m * z)] = r;
        }
  }
  return tree;
}

BlockOctree BlockOctree::FromNodes(int b, std::span<const ValueRange> nodes) {
  assert((b == 4 || b == 8) && nodes.size() == static_cast<size_t>(NodeCount(b)));
  BlockOctree tree;
  tree.b_ = b;
  std::copy(nodes.begin(), nodes.end(), tree.nodes_.begin());
  return tree;
}

}  // namespace voxstore::index
