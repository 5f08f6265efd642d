#include "index/partition/span_space_striping.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace voxstore::index {
namespace {

// Smallest s with s·s >= v.
uint64_t CeilSqrt(uint64_t v) {
  uint64_t s = static_cast<uint64_t>(std::sqrt(static_cast<double>(v)));
  while (s * s < v) ++s;
  while (s > 0 && (s - 1) * (s - 1) >= v) --s;
  return s;
}

}  // namespace

StripingPlan PlanStriping(uint64_t metacells, int partitions) {
  assert(partitions >= 1);
  StripingPlan plan{metacells, partitions, 1, 0};
  if (metacells == 0) return plan;
  plan.set_size = CeilSqrt(static_cast<uint64_t>(partitions) * metacells);
  plan.sets = (metacells + plan.set_size - 1) / plan.set_size;
  return plan;
}

std::vector<std::vector<MetacellInterval>> StripeIntervals(std::span<const MetacellInterval> intervals,
                                                           int partitions) {
  const StripingPlan plan = PlanStriping(intervals.size(), partitions);
  std::vector<MetacellInterval> order(intervals.begin(), intervals.end());
  std::sort(order.begin(), order.end(), [](const MetacellInterval& a, const MetacellInterval& b) {
    return a.vmax != b.vmax ? a.vmax > b.vmax : a.id < b.id;
  });
  for (uint64_t first = 0; first < order.size(); first += plan.set_size) {
    const auto begin = order.begin() + static_cast<std::ptrdiff_t>(first);
    const auto end = order.begin() + static_cast<std::ptrdiff_t>(std::min<uint64_t>(first + plan.set_size, order.size()));
    std::sort(begin, end, [](const MetacellInterval& a, const MetacellInterval& b) {
      return a.vmin != b.vmin ? a.vmin < b.vmin : a.id < b.id;
    });
  }
  std::vector<std::vector<MetacellInterval>> out(static_cast<size_t>(partitions));
  for (auto& part : out) part.reserve(order.size() / static_cast<size_t>(partitions) + 1);
  for (size_t i = 0; i < order.size(); ++i) out[i % static_cast<size_t>(partitions)].push_back(order[i]);
  return out;
}

double BalanceBound(uint64_t metacells, int partitions) {
  return 2.0 * std::sqrt(static_cast<double>(metacells) / partitions);
}

uint64_t GuaranteedImbalance(const StripingPlan& plan) {
  if (plan.metacells == 0) return 0;
  const uint64_t p = static_cast<uint64_t>(plan.partitions);
  return plan.sets - 1 + (plan.set_size + p - 1) / p;
}

std::vector<uint64_t> CountActivePerPartition(const std::vector<std::vector<MetacellInterval>>& partitions,
                                              double iso) {
  std::vector<uint64_t> counts;
  counts.reserve(partitions.size());
  for (const auto& part : partitions) {
    counts.push_back(static_cast<uint64_t>(std::count_if(
        part.begin(), part.end(), [iso](const MetacellInterval& iv) { return iv.vmin < iso && iso <= iv.vmax; })));
  }
  return counts;
}

BalanceRow MeasureBalance(const std::vector<std::vector<MetacellInterval>>& partitions, double iso) {
  const std::vector<uint64_t> counts = CountActivePerPartition(partitions, iso);
  BalanceRow row;
  row.iso = iso;
  if (counts.empty()) return row;
  row.max_active = *std::max_element(counts.begin(), counts.end());
  row.min_active = *std::min_element(counts.begin(), counts.end());
  for (uint64_t c : counts) row.active += c;
  return row;
}

}  // namespace voxstore::index
