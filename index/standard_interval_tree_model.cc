#include "index/standard_interval_tree_model.h"

#include <algorithm>

#include "index/span_space_partition.h"

namespace voxstore::index {

uint64_t StandardIntervalTreeBytes(uint64_t nodes, uint64_t distinct_intervals, ScalarType type,
                                   size_t pointer_bytes) {
  const uint64_t t = ScalarSize(type);
  return nodes * (t + 5) + 2 * distinct_intervals * (2 * t + pointer_bytes);
}

StandardIntervalTreeSize ModelStandardIntervalTree(const std::vector<MetacellInterval>& intervals, ScalarType type,
                                                   size_t pointer_bytes) {
  std::vector<MetacellInterval> distinct(intervals.begin(), intervals.end());
  for (MetacellInterval& iv : distinct) iv.id = 0;
  auto key_less = [](const MetacellInterval& a, const MetacellInterval& b) {
    return a.vmin != b.vmin ? a.vmin < b.vmin : a.vmax < b.vmax;
  };
  auto key_equal = [](const MetacellInterval& a, const MetacellInterval& b) {
    return a.vmin == b.vmin && a.vmax == b.vmax;
  };
  std::sort(distinct.begin(), distinct.end(), key_less);
  distinct.erase(std::unique(distinct.begin(), distinct.end(), key_equal), distinct.end());

  StandardIntervalTreeSize size;
  size.distinct_intervals = distinct.size();
  SpanSpacePartition partition(distinct);
  partition.Visit([&](const PartitionNode&) { ++size.nodes; });
  size.bytes = StandardIntervalTreeBytes(size.nodes, size.distinct_intervals, type, pointer_bytes);
  return size;
}

}  // namespace voxstore::index
