// Span-space striping: how a partitioned store spreads its metacells over p ranks (dissertation
// §4.4.1) so that every isovalue's active metacells split almost evenly (§4.4.2).
//
// THE SCHEME. Sort the N stored metacells by decreasing vmax (ties: increasing id), cut the
// sequence into consecutive sets of S metacells, re-sort each set by increasing vmin (ties:
// increasing id), and deal the whole sequence round-robin: its i-th metacell goes to partition
// i mod p. The result depends only on the intervals and p (deterministic).
//
// WHAT N COUNTS. N is the number of stored metacells, not of distinct (vmin, vmax) pairs. §4.4.1
// distributes "the N input metacells", the lemma's N*/p counts active metacells, and the striping
// deals metacells one by one; Table 4.2's "number of intervals" is the same count (its one-byte
// LLNL set has N = 5,629,653, while a one-byte volume has at most 256·257/2 = 32,896 distinct
// intervals). Each stored metacell is one interval, so both readings agree once duplicates count.
//
// SET SIZE. The text cuts the sorted metacells into sqrt(N/p) sets of sqrt(pN) metacells each, and
// the proof needs exactly that shape: within a set whose every vmax is >= λ the active metacells are
// a prefix of the vmin order, so dealing it round-robin puts equal counts (±1) on every partition;
// the sets precede, in vmax order, at most one set that λ cuts, whose active metacells number at
// most ceil(S/p) per partition. Hence max − min <= (K − 1) + ceil(S/p) for K = ceil(N/S) sets. We take
// S = ceil(sqrt(p·N)), which gives K <= ceil(sqrt(N/p)) and ceil(S/p) = ceil(sqrt(N/p)), so the
// guaranteed difference is at most 2·ceil(sqrt(N/p)) − 1 (GuaranteedImbalance): the lemma's
// 2·sqrt(N/p) up to rounding. (Sets of sqrt(N/p) metacells would make sqrt(pN) sets and only bound
// the difference by about sqrt(pN).)
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "storage/metacell/metacell_grid.h"

namespace voxstore::index {

// The shape of the striping of n metacells over p partitions.
struct StripingPlan {
  uint64_t metacells = 0;  // N
  int partitions = 1;      // p
  uint64_t set_size = 1;   // S = ceil(sqrt(p·N)) (1 when N == 0)
  uint64_t sets = 0;       // K = ceil(N / S)
};

// REQUIRES: p >= 1.
StripingPlan PlanStriping(uint64_t metacells, int partitions);

// The metacells of each partition, in the order they were dealt: result[r] holds the intervals
// dealt to partition r (sizes differ by at most one, partition 0 the largest).
// REQUIRES: p >= 1; vmin <= vmax and no NaN.
std::vector<std::vector<MetacellInterval>> StripeIntervals(std::span<const MetacellInterval> intervals,
                                                           int partitions);

// The lemma's bound on max − min active metacells per partition: 2·sqrt(N/p).
double BalanceBound(uint64_t metacells, int partitions);
// The bound this implementation guarantees for every λ: (K − 1) + ceil(S/p), at most
// 2·ceil(sqrt(N/p)) − 1 (see SET SIZE above); 0 when N == 0.
uint64_t GuaranteedImbalance(const StripingPlan& plan);

// Active metacells (vmin < λ <= vmax) in each partition, by brute force.
std::vector<uint64_t> CountActivePerPartition(const std::vector<std::vector<MetacellInterval>>& partitions,
                                              double iso);

// One line of Tables 4.2/4.3 for one λ.
struct BalanceRow {
  double iso = 0;
  uint64_t active = 0;  // N*: active metacells over all partitions
  uint64_t max_active = 0, min_active = 0;
  uint64_t max_minus_min() const { return max_active - min_active; }
};

// The row for `iso` over the given partitions.
BalanceRow MeasureBalance(const std::vector<std::vector<MetacellInterval>>& partitions, double iso);

}  // namespace voxstore::index
