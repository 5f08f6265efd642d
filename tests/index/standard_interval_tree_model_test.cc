#include "index/standard_interval_tree_model.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "index/compact_interval_tree.h"
#include "tests/index/test_intervals.h"

namespace voxstore::index {
namespace {

TEST(StandardIntervalTreeModelTest, MatchesHandComputedSizes) {
  // Distinct endpoints {0,1,2,3,4,5,6,9}: root split 3 keeps [1,5], [3,5], [2,4]; left child [0,1],
  // right child [6,9]: 3 nodes, N = 5 (the repeated [1,5] counts once).
  const std::vector<MetacellInterval> intervals = {{1, 5, 0}, {3, 5, 1}, {2, 4, 2}, {0, 1, 3}, {6, 9, 4}, {1, 5, 5}};
  const StandardIntervalTreeSize u8 = ModelStandardIntervalTree(intervals, ScalarType::kUint8);
  EXPECT_EQ(u8.nodes, 3u);
  EXPECT_EQ(u8.distinct_intervals, 5u);
  EXPECT_EQ(u8.bytes, 3u * (1 + 5) + 2u * 5 * (2 * 1 + 4));  // 78
  EXPECT_EQ(ModelStandardIntervalTree(intervals, ScalarType::kUint16).bytes, 3u * 7 + 2u * 5 * (4 + 4));
  EXPECT_EQ(ModelStandardIntervalTree(intervals, ScalarType::kFloat32).bytes, 3u * 9 + 2u * 5 * (8 + 4));
  EXPECT_EQ(ModelStandardIntervalTree(intervals, ScalarType::kUint8, 8).bytes, 3u * 6 + 2u * 5 * (2 + 8));

  // {[1,3], [2,5], [6,8]}: endpoints {1,2,3,5,6,8}, root split 3 keeps [1,3], [2,5]; right child [6,8].
  const StandardIntervalTreeSize two = ModelStandardIntervalTree({{1, 3, 0}, {2, 5, 1}, {6, 8, 2}, {1, 3, 3}}, ScalarType::kUint8);
  EXPECT_EQ(two.nodes, 2u);
  EXPECT_EQ(two.bytes, 2u * 6 + 2u * 3 * 6);  // 48

  EXPECT_EQ(ModelStandardIntervalTree({}, ScalarType::kUint8).bytes, 0u);
}

TEST(StandardIntervalTreeModelTest, ReproducesTable41StandardSizes) {
  // Table 4.1's standard sizes are 2·N·(2t + 4) bytes plus node headers (at most n of them).
  EXPECT_NEAR(StandardIntervalTreeBytes(0, 18970, ScalarType::kUint8) / 1024.0, 222.3, 0.05);    // RMI
  EXPECT_NEAR(StandardIntervalTreeBytes(0, 756982, ScalarType::kUint16) / 1048576.0, 11.6, 0.05);  // MRBrain
  EXPECT_NEAR(StandardIntervalTreeBytes(0, 24507104, ScalarType::kFloat32) / 1048576.0, 560.9, 0.05);  // Pressure
}

TEST(StandardIntervalTreeModelTest, StandardIsAtLeastTwiceTheCompactTree) {
  uint32_t seed = 20;
  for (ScalarType type : {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16, ScalarType::kFloat32}) {
    const auto [lo, hi] = testing::SyntheticRange(type);
    const VolumeInfo info{{81, 65, 49}, type};
    const auto intervals = testing::StoredIntervals(info, testing::SyntheticVolume(info.dims, type, ++seed, lo, hi), 4);
    const CompactIntervalTreeStats compact = CompactIntervalTree::Build(intervals, type).stats();
    const StandardIntervalTreeSize standard = ModelStandardIntervalTree(intervals, type);
    SCOPED_TRACE(std::string(ScalarTypeName(type)) + ": standard " + std::to_string(standard.bytes) + " B, compact " +
                 std::to_string(compact.serialized_bytes) + " B");
    // Same split rule over the same endpoints: the same tree shape, the same N.
    EXPECT_EQ(standard.nodes, compact.nodes);
    EXPECT_EQ(standard.distinct_intervals, compact.distinct_intervals);
    // §4.2.3: the standard tree stores every distinct interval twice, the compact one at most one entry
    // per distinct interval, with the same fields (two endpoints, one pointer) and node headers.
    const uint64_t t = ScalarSize(type);
    EXPECT_GE(2 * standard.distinct_intervals * (2 * t + 4), 2 * compact.entries * (2 * t + 4));
    if (type != ScalarType::kFloat32) {
      // With few distinct values many metacells share a vmax, and the whole index is >= 2x smaller.
      EXPECT_GE(standard.bytes, 2 * compact.serialized_bytes);
    }
  }
}

}  // namespace
}  // namespace voxstore::index
