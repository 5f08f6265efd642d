#include "render/tile_schedule.h"

#include <gtest/gtest.h>

#include <set>

namespace voxstore::render {
namespace {

TEST(TileScheduleTest, ZOrderVisitsEveryTileOnceInMortonOrder) {
  const auto tiles = ZOrderTiles(37, 20);  // 5 x 3 tiles
  ASSERT_EQ(tiles.size(), 15u);
  std::set<std::pair<int, int>> seen;
  for (const Tile& t : tiles) seen.insert({t.x0, t.y0});
  EXPECT_EQ(seen.size(), 15u);
  EXPECT_EQ(tiles[0].x0, 0);
  EXPECT_EQ(tiles[1].x0, 8);  // (1,0), then (0,1), (1,1)
  EXPECT_EQ(tiles[2].y0, 8);
  EXPECT_EQ(tiles[3].x0, 8);
  EXPECT_EQ(tiles[3].y0, 8);
}

TEST(TileScheduleTest, GroupsCoverAllTilesAndShrink) {
  std::vector<int64_t> weights(256);
  for (size_t i = 0; i < weights.size(); ++i) weights[i] = (i % 7 == 0) ? 0 : 16;
  const int threads = 4;
  const auto groups = GroupTilesByWeight(weights, threads);
  int expected_first = 0;
  std::vector<int64_t> group_weight;
  for (const TileGroup& g : groups) {
    ASSERT_EQ(g.first, expected_first);
    ASSERT_LT(g.first, g.last);
    expected_first = g.last;
    int64_t w = 0;
    for (int i = g.first; i < g.last; ++i) w += weights[i];
    group_weight.push_back(w);
  }
  EXPECT_EQ(expected_first, 256);
  int64_t total = 0;
  for (int64_t w : weights) total += w;
  // The first p groups share the first half of the weight; later groups are lighter.
  for (int g = 0; g < threads; ++g) EXPECT_NEAR(group_weight[g], total / 2.0 / threads, 16);
  EXPECT_LT(group_weight.back(), group_weight.front());
  EXPECT_EQ(GroupTilesByWeight(std::vector<int64_t>(5, 0), 2).size(), 1u);
}

}  // namespace
}  // namespace voxstore::render
