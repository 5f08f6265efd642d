#include "index/compact_interval_tree.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <type_traits>

#include "index/span_space_partition.h"

namespace voxstore::index {

uint64_t CompactIntervalTree::BoundaryCount(uint64_t position, uint64_t count, uint32_t records_per_chunk) {
  if (records_per_chunk == 0 || count == 0) return 0;
  return (position + count - 1) / records_per_chunk - position / records_per_chunk;
}

CompactIntervalTree CompactIntervalTree::Build(std::vector<MetacellInterval> intervals, ScalarType type,
                                               uint32_t records_per_chunk) {
  CompactIntervalTree tree;
  tree.type_ = type;
  tree.records_per_chunk_ = records_per_chunk;
  tree.records_ = intervals.size();
  tree.record_order_.reserve(intervals.size());
  SpanSpacePartition partition(intervals);
  intervals = {};  // the partition holds what is needed; free the input early
  const std::vector<double>& values = partition.values();
  tree.distinct_endpoints_ = values.size();
  assert(VisitScalarType(type, [&]<typename T>() {
    return std::all_of(values.begin(), values.end(), [](double v) {  // representable in T
      if constexpr (std::is_floating_point_v<T>) {
        return static_cast<double>(static_cast<T>(v)) == v;
      } else {
        return v >= std::numeric_limits<T>::lowest() && v <= std::numeric_limits<T>::max() && v == std::floor(v);
      }
    });
  }));

  partition.Visit([&](const PartitionNode& pn) {
    Node node;
    node.split = values[pn.split];
    node.first_entry = tree.entries_.size();
    if (pn.parent >= 0) {
      Node& parent = tree.nodes_[static_cast<size_t>(pn.parent)];
      (pn.is_right ? parent.right : parent.left) = pn.index;
    }
    // Bricks in decreasing vmax; inside a brick increasing vmin, ties by increasing id.
    std::sort(pn.intervals.begin(), pn.intervals.end(), [](const RankedInterval& a, const RankedInterval& b) {
      if (a.hi != b.hi) return a.hi > b.hi;
      if (a.lo != b.lo) return a.lo < b.lo;
      return a.id < b.id;
    });
    for (size_t i = 0; i < pn.intervals.size();) {
      const RankedInterval& first = pn.intervals[i];
      Entry entry{values[first.hi], values[first.lo], tree.record_order_.size(), 0, tree.boundary_vmins_.size()};
      uint32_t previous_lo = first.lo;
      tree.distinct_intervals_ += 1;
      for (; i < pn.intervals.size() && pn.intervals[i].hi == first.hi; ++i) {
        if (pn.intervals[i].lo != previous_lo) ++tree.distinct_intervals_;
        previous_lo = pn.intervals[i].lo;
        const uint64_t position = tree.record_order_.size();
        if (records_per_chunk != 0 && entry.count > 0 && position % records_per_chunk == 0) {
          tree.boundary_vmins_.push_back(values[pn.intervals[i].lo]);
        }
        tree.record_order_.push_back(pn.intervals[i].id);
        ++entry.count;
      }
      tree.entries_.push_back(entry);
    }
    node.entry_count = tree.entries_.size() - node.first_entry;
    tree.nodes_.push_back(node);
  });
  return tree;
}

void CompactIntervalTree::Query(double lambda, std::vector<BrickRange>* out) const {
  out->clear();
  int64_t at = nodes_.empty() ? -1 : 0;
  while (at >= 0) {
    const Node& node = nodes_[static_cast<size_t>(at)];
    const Entry* begin = entries_.data() + node.first_entry;
    const Entry* end = begin + node.entry_count;
    if (lambda > node.split) {
      // Case 1: all kept intervals have vmin < λ; the bricks with vmax >= λ lead the node's list.
      const Entry* stop = std::partition_point(begin, end, [&](const Entry& e) { return e.vmax >= lambda; });
      if (stop != begin) {
        BrickRange range{begin->position, stop[-1].position + stop[-1].count - begin->position, false,
                         false, stop[-1].vmax, begin->smallest_vmin};
        for (const Entry* e = begin; e != stop; ++e) range.smallest_vmin = std::min(range.smallest_vmin, e->smallest_vmin);
        out->push_back(range);
      }
      at = node.right;
    } else {
      // Case 2 (λ <= split, or NaN): all kept intervals have vmax >= λ; read each brick's prefix
      // with vmin < λ, skipping bricks whose smallest vmin is not below λ; with the chunk summary,
      // cut before the first chunk of the brick that starts at a record with vmin >= λ.
      for (const Entry* e = begin; e != end; ++e) {
        if (!(e->smallest_vmin < lambda)) continue;
        BrickRange range{e->position, e->count, true, records_per_chunk_ != 0, e->vmax, e->smallest_vmin};
        if (range.bounded) {
          const double* first = boundary_vmins_.data() + e->first_boundary;
          const double* last = first + BoundaryCount(e->position, e->count, records_per_chunk_);
          const uint64_t below = static_cast<uint64_t>(
              std::partition_point(first, last, [&](double vmin) { return vmin < lambda; }) - first);
          if (first + below != last) {
            range.record_count = (e->position / records_per_chunk_ + below + 1) * records_per_chunk_ - e->position;
          }
        }
        out->push_back(range);
      }
      at = lambda < node.split ? node.left : -1;
    }
  }
}

CompactIntervalTreeStats CompactIntervalTree::stats() const {
  CompactIntervalTreeStats s;
  s.nodes = nodes_.size();
  s.entries = entries_.size();
  s.records = records_;
  s.distinct_intervals = distinct_intervals_;
  s.distinct_endpoints = distinct_endpoints_;
  s.serialized_bytes = SerializedSize();
  return s;
}

}  // namespace voxstore::index
