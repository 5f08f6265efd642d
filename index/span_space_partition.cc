#include "index/span_space_partition.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace voxstore::index {

SpanSpacePartition::SpanSpacePartition(const std::vector<MetacellInterval>& intervals) {
  values_.reserve(2 * intervals.size());
  for (const MetacellInterval& iv : intervals) {
    assert(!std::isnan(iv.vmin) && !std::isnan(iv.vmax) && iv.vmin <= iv.vmax);
    values_.push_back(iv.vmin);
    values_.push_back(iv.vmax);
  }
  std::sort(values_.begin(), values_.end());
  values_.erase(std::unique(values_.begin(), values_.end()), values_.end());
  values_.shrink_to_fit();
  auto rank = [&](double v) {
    return static_cast<uint32_t>(std::lower_bound(values_.begin(), values_.end(), v) - values_.begin());
  };
  items_.reserve(intervals.size());
  for (const MetacellInterval& iv : intervals) items_.push_back({rank(iv.vmin), rank(iv.vmax), iv.id});
  stamp_.assign(values_.size(), 0);
}

void SpanSpacePartition::Visit(const std::function<void(const PartitionNode&)>& visit) {
  Split(std::span<RankedInterval>(items_), -1, false, 0, visit);
}

void SpanSpacePartition::Split(std::span<RankedInterval> items, int64_t parent, bool is_right, int depth,
                               const std::function<void(const PartitionNode&)>& visit) {
  if (items.empty()) return;
  const int64_t index = next_index_++;
  const int64_t tag = index + 1;
  // Mark the distinct endpoints of the subtree. They all lie in [lo, hi], and the subtrees of one
  // level have disjoint rank ranges, so the scans below cost O(n) per level.
  uint32_t lo = std::numeric_limits<uint32_t>::max(), hi = 0;
  for (const RankedInterval& it : items) {
    stamp_[it.lo] = tag;
    stamp_[it.hi] = tag;
    lo = std::min(lo, it.lo);
    hi = std::max(hi, it.hi);
  }
  int64_t distinct = 0;
  for (uint32_t r = lo; r <= hi; ++r) distinct += stamp_[r] == tag;
  int64_t target = (distinct - 1) / 2;  // lower median
  uint32_t split = lo;
  for (uint32_t r = lo; r <= hi; ++r) {
    if (stamp_[r] == tag && target-- == 0) {
      split = r;
      break;
    }
  }
  auto left_end = std::partition(items.begin(), items.end(), [&](const RankedInterval& it) { return it.hi < split; });
  auto node_end = std::partition(left_end, items.end(), [&](const RankedInterval& it) { return it.lo <= split; });
  const std::span<RankedInterval> left(items.begin(), left_end);
  const std::span<RankedInterval> node(left_end, node_end);
  const std::span<RankedInterval> right(node_end, items.end());
  visit(PartitionNode{index, parent, is_right, depth, split, !left.empty(), !right.empty(), node});
  Split(left, index, false, depth + 1, visit);
  Split(right, index, true, depth + 1, visit);
}

}  // namespace voxstore::index
