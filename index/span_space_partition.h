// SpanSpacePartition: the recursive median split of span space shared by the compact interval
// tree (§4.2.2) and the size model of the standard interval tree (§4.2.1).
//
// Each node of the recursion takes the intervals assigned to its subtree, picks as its split value
// the LOWER median of their distinct endpoint values (with k distinct values v_0 < … < v_{k−1}, the
// value v_{(k−1)/2}; for even k that is the k/2-th smallest), keeps the intervals with
// vmin <= split <= vmax, and hands those with vmax < split to its left child and those with
// vmin > split to its right child. The split is an endpoint of a kept interval, so every node keeps
// at least one interval; each child sees at most half of its parent's distinct endpoints, so the
// depth is at most floor(log2 n) + 1 for n distinct endpoints.
//
// Endpoints are handled as ranks into values() (the sorted distinct endpoints of all intervals),
// which makes the split of a whole tree level O(intervals + n) and the build O((N + n) log n) plus
// the initial sort. Thread safety: single-threaded; the object is consumed by Visit().
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "storage/metacell/metacell_grid.h"

namespace voxstore::index {

// An interval as ranks of its endpoints in SpanSpacePartition::values().
struct RankedInterval {
  uint32_t lo = 0, hi = 0;  // ranks of vmin, vmax
  uint32_t id = 0;
};

struct PartitionNode {
  int64_t index = 0;      // pre-order number of the node: 0 for the root, then left subtree, right subtree
  int64_t parent = -1;    // pre-order number of the parent, -1 for the root
  bool is_right = false;  // the node is its parent's right child
  int depth = 0;          // 0 for the root
  uint32_t split = 0;     // rank of the split value
  bool has_left = false, has_right = false;
  // The intervals kept at this node (lo <= split <= hi), in no particular order; the visitor may
  // reorder them.
  std::span<RankedInterval> intervals;
};

class SpanSpacePartition {
 public:
  // REQUIRES: every interval has vmin <= vmax and no NaN endpoint.
  explicit SpanSpacePartition(const std::vector<MetacellInterval>& intervals);

  // The distinct endpoint values of all intervals, increasing (n = values().size()).
  const std::vector<double>& values() const { return values_; }

  // Calls visit once per node, in pre-order (node, left subtree, right subtree). Call once.
  void Visit(const std::function<void(const PartitionNode&)>& visit);

 private:
  void Split(std::span<RankedInterval> items, int64_t parent, bool is_right, int depth,
             const std::function<void(const PartitionNode&)>& visit);

  std::vector<double> values_;
  std::vector<RankedInterval> items_;
  std::vector<int64_t> stamp_;  // per rank: 1 + pre-order number of the last node that saw it
  int64_t next_index_ = 0;
};

}  // namespace voxstore::index
