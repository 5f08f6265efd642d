#include "index/span_space_partition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "tests/index/test_intervals.h"

namespace voxstore::index {
namespace {

struct Seen {
  PartitionNode node;
  std::vector<MetacellInterval> kept;  // copied out of the span during the visit
  std::vector<MetacellInterval> subtree;
};

// Checks every documented property of the partition against a direct computation.
void CheckPartition(const std::vector<MetacellInterval>& intervals) {
  SpanSpacePartition partition(intervals);
  const std::vector<double> values = partition.values();
  std::set<double> endpoints;
  for (const MetacellInterval& iv : intervals) endpoints.insert({iv.vmin, iv.vmax});
  ASSERT_EQ(values, std::vector<double>(endpoints.begin(), endpoints.end()));

  std::vector<Seen> seen;
  partition.Visit([&](const PartitionNode& pn) {
    Seen s{pn, {}, {}};
    for (const RankedInterval& r : pn.intervals) s.kept.push_back({values[r.lo], values[r.hi], r.id});
    seen.push_back(std::move(s));
  });
  ASSERT_EQ(seen.empty(), intervals.empty());
  size_t visited = 0;
  int max_depth = 0;
  for (size_t i = 0; i < seen.size(); ++i) {
    const PartitionNode& pn = seen[i].node;
    EXPECT_EQ(pn.index, static_cast<int64_t>(i));
    EXPECT_FALSE(seen[i].kept.empty());
    if (i == 0) {
      EXPECT_EQ(pn.parent, -1);
      EXPECT_EQ(pn.depth, 0);
    } else {
      ASSERT_GE(pn.parent, 0);
      ASSERT_LT(pn.parent, static_cast<int64_t>(i));
      const PartitionNode& parent = seen[static_cast<size_t>(pn.parent)].node;
      EXPECT_EQ(pn.depth, parent.depth + 1);
      EXPECT_TRUE(pn.is_right ? parent.has_right : parent.has_left);
      if (!pn.is_right) {
        EXPECT_EQ(pn.parent, pn.index - 1) << "a left child follows its parent in pre-order";
      }
    }
    for (const MetacellInterval& iv : seen[i].kept) {
      EXPECT_TRUE(iv.vmin <= values[pn.split] && values[pn.split] <= iv.vmax);
    }
    visited += seen[i].kept.size();
    max_depth = std::max(max_depth, pn.depth);
  }
  EXPECT_EQ(visited, intervals.size());
  if (!values.empty()) {
    EXPECT_LE(max_depth, static_cast<int>(std::floor(std::log2(values.size()))) + 1);
  }

  // Subtrees bottom-up (children have larger pre-order numbers than their parent).
  for (size_t i = seen.size(); i-- > 0;) {
    Seen& s = seen[i];
    s.subtree.insert(s.subtree.end(), s.kept.begin(), s.kept.end());
    std::set<double> distinct;
    for (const MetacellInterval& iv : s.subtree) distinct.insert({iv.vmin, iv.vmax});
    const double lower_median = *std::next(distinct.begin(), static_cast<long>((distinct.size() - 1) / 2));
    EXPECT_EQ(values[s.node.split], lower_median) << "node " << i;
    if (s.node.parent >= 0) {
      Seen& parent = seen[static_cast<size_t>(s.node.parent)];
      const double split = values[parent.node.split];
      for (const MetacellInterval& iv : s.subtree) EXPECT_TRUE(s.node.is_right ? iv.vmin > split : iv.vmax < split);
      parent.subtree.insert(parent.subtree.end(), s.subtree.begin(), s.subtree.end());
    }
  }
}

TEST(SpanSpacePartitionTest, SplitsAtLowerMedianOfDistinctEndpoints) {
  // Endpoints {1, 2, 3, 5}: four values, the lower median is the second smallest, 2.
  const std::vector<MetacellInterval> intervals = {{1, 3, 0}, {2, 5, 1}, {1, 3, 2}};
  SpanSpacePartition partition(intervals);
  std::vector<double> splits;
  partition.Visit([&](const PartitionNode& pn) { splits.push_back(partition.values()[pn.split]); });
  EXPECT_EQ(splits, std::vector<double>{2});
  CheckPartition(intervals);
}

TEST(SpanSpacePartitionTest, PropertiesHoldOnRandomAndVolumeIntervals) {
  CheckPartition({});
  CheckPartition({{4, 4, 9}});
  for (int range : {0, 1, 5, 60, 1000}) {
    SCOPED_TRACE("range " + std::to_string(range));
    CheckPartition(testing::RandomIntervals(700, range, static_cast<uint32_t>(range)));
  }
  const VolumeInfo info{{33, 21, 27}, ScalarType::kFloat32};
  CheckPartition(testing::StoredIntervals(info, testing::SyntheticVolume(info.dims, info.type, 3, -1, 1), 4));
}

}  // namespace
}  // namespace voxstore::index
