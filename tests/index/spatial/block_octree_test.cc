#include "index/spatial/block_octree.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace voxstore::index {
namespace {

// Range over the vertices of the real cells of [x0, x0+s) x ... (brute force).
ValueRange Brute(const std::vector<float>& v, int b, std::array<int, 3> cells, int x0, int y0, int z0, int s) {
  ValueRange r;
  const int side = b + 1;
  for (int cz = z0; cz < z0 + s; ++cz)
    for (int cy = y0; cy < y0 + s; ++cy)
      for (int cx = x0; cx < x0 + s; ++cx) {
        if (cx >= cells[0] || cy >= cells[1] || cz >= cells[2]) continue;
        for (int c = 0; c < 8; ++c)
          r.Extend(v[(cx + (c & 1)) + side * ((cy + ((c >> 1) & 1)) + side * (cz + (c >> 2)))]);
      }
  return r;
}

TEST(BlockOctreeTest, NodeRangesMatchBruteForceForFullAndPartialBlocks) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-50, 50);
  for (int b : {4, 8}) {
    for (std::array<int, 3> cells : {std::array<int, 3>{b, b, b}, {3, b, 1}, {1, 2, b - 1}}) {
      std::vector<float> v(static_cast<size_t>((b + 1) * (b + 1) * (b + 1)));
      for (float& x : v) x = u(rng);
      BlockOctree t = BlockOctree::Build(v.data(), b, cells);
      ASSERT_EQ(t.leaf_level(), b == 4 ? 1 : 2);
      for (int level = 0; level <= t.leaf_level(); ++level) {
        const int n = 1 << level, s = b >> level;
        for (int z = 0; z < n; ++z)
          for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
              EXPECT_EQ(t.node(level, x, y, z), Brute(v, b, cells, x * s, y * s, z * s, s))
                  << "b " << b << " level " << level << " node " << x << "," << y << "," << z;
      }
    }
  }
}

TEST(BlockOctreeTest, SizesFollowTheNodeCount) {
  EXPECT_EQ(BlockOctree::NodeCount(4), 9);
  EXPECT_EQ(BlockOctree::NodeCount(8), 73);
  EXPECT_EQ(BlockOctree::SerializedBytes(8, ScalarType::kUint8), 146u);
  EXPECT_EQ(BlockOctree::SerializedBytes(4, ScalarType::kUint16), 36u);
}

}  // namespace
}  // namespace voxstore::index
