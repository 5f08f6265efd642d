// Span-space striping (§4.4.1): the deal follows the two sorts, and the load-balance lemma (§4.4.2)
// holds for every isovalue on adversarial, synthetic and real intervals.
#include "index/partition/span_space_striping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "storage/metacell/metacell_encoder.h"
#include "storage/metacell/metacell_record.h"
#include "storage/procedural/procedural_source.h"
#include "tests/support/test_support.h"

namespace voxstore::index {
namespace {

std::vector<MetacellInterval> RandomIntervals(size_t n, int levels, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, levels - 1);
  std::vector<MetacellInterval> out;
  for (size_t i = 0; i < n; ++i) {
    int a = value(rng), b = value(rng);
    if (a == b) b = a + 1;
    out.push_back({static_cast<double>(std::min(a, b)), static_cast<double>(std::max(a, b)), static_cast<uint32_t>(i * 7 + 3)});
  }
  std::shuffle(out.begin(), out.end(), rng);
  return out;
}

// Isovalues that can change an active set: each endpoint and just above it, at most `limit` of
// them (evenly picked).
std::vector<double> CriticalIsovalues(const std::vector<MetacellInterval>& intervals, size_t limit) {
  std::set<double> values;
  for (const auto& iv : intervals) {
    for (double v : {iv.vmin, iv.vmax}) {
      values.insert(v);
      values.insert(v + 0.5);
    }
  }
  const std::vector<double> all(values.begin(), values.end());
  std::vector<double> out;
  const size_t stride = (all.size() + limit - 1) / limit;
  for (size_t i = 0; i < all.size(); i += stride) out.push_back(all[i]);
  return out;
}

uint64_t BruteForceActive(const std::vector<MetacellInterval>& intervals, double iso) {
  return static_cast<uint64_t>(std::count_if(intervals.begin(), intervals.end(), [&](const MetacellInterval& iv) {
    return iv.vmin < iso && iso <= iv.vmax;
  }));
}

// Checks the lemma for every critical λ; returns the largest max − min seen.
uint64_t ExpectBalanced(const std::vector<MetacellInterval>& intervals, int p, bool paper_bound) {
  const auto parts = StripeIntervals(intervals, p);
  const StripingPlan plan = PlanStriping(intervals.size(), p);
  const uint64_t guaranteed = GuaranteedImbalance(plan);
  const double x = std::sqrt(static_cast<double>(intervals.size()) / p);
  EXPECT_LE(static_cast<double>(guaranteed), 2 * std::ceil(x) - 1 + 1e-9);
  uint64_t worst = 0;
  for (double iso : CriticalIsovalues(intervals, paper_bound ? 120 : 100000)) {
    const BalanceRow row = MeasureBalance(parts, iso);
    EXPECT_EQ(row.active, BruteForceActive(intervals, iso)) << "iso " << iso;
    EXPECT_LE(row.max_minus_min(), guaranteed) << "iso " << iso << " p " << p;
    if (paper_bound) {
      EXPECT_LE(static_cast<double>(row.max_minus_min()), BalanceBound(intervals.size(), p)) << "iso " << iso;
    }
    EXPECT_LE(static_cast<double>(row.max_active), static_cast<double>(row.active) / p + guaranteed);
    worst = std::max(worst, row.max_minus_min());
  }
  return worst;
}

TEST(SpanSpaceStripingTest, PlansSqrtNOverPSetsOfSqrtPNMetacells) {
  const StripingPlan plan = PlanStriping(1600, 4);
  EXPECT_EQ(plan.set_size, 80u);  // sqrt(4 · 1600)
  EXPECT_EQ(plan.sets, 20u);      // sqrt(1600 / 4)
  EXPECT_EQ(PlanStriping(1601, 4).set_size, 81u);
  EXPECT_EQ(PlanStriping(0, 4).sets, 0u);
  EXPECT_DOUBLE_EQ(BalanceBound(1600, 4), 40.0);
  EXPECT_EQ(GuaranteedImbalance(PlanStriping(1600, 4)), 39u);  // (20 − 1) + 80 / 4
}

TEST(SpanSpaceStripingTest, DealsTheTwiceSortedSequenceRoundRobin) {
  const auto intervals = RandomIntervals(1000, 40, 1);
  const int p = 3;
  const auto parts = StripeIntervals(intervals, p);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].size(), 334u);
  EXPECT_EQ(parts[1].size(), 333u);
  EXPECT_EQ(parts[2].size(), 333u);
  // Re-interleave the partitions into the dealt sequence and check both sorts.
  std::vector<MetacellInterval> dealt;
  for (size_t i = 0; i < intervals.size(); ++i) dealt.push_back(parts[i % p][i / p]);
  const uint64_t s = PlanStriping(intervals.size(), p).set_size;
  std::set<uint32_t> ids;
  for (size_t i = 0; i < dealt.size(); ++i) {
    ids.insert(dealt[i].id);
    if (i + 1 < dealt.size() && (i + 1) % s != 0) {
      EXPECT_TRUE(dealt[i].vmin < dealt[i + 1].vmin ||
                  (dealt[i].vmin == dealt[i + 1].vmin && dealt[i].id < dealt[i + 1].id))
          << "set order at " << i;
    }
    if ((i + 1) % s == 0 && i + 1 < dealt.size()) {
      double lowest = dealt[i].vmax, highest = dealt[i + 1].vmax;
      for (size_t j = i + 1 - s; j <= i; ++j) lowest = std::min(lowest, dealt[j].vmax);
      for (size_t j = i + 1; j < std::min(dealt.size(), i + 1 + s); ++j) highest = std::max(highest, dealt[j].vmax);
      EXPECT_GE(lowest, highest) << "sets out of vmax order at " << i;
    }
  }
  EXPECT_EQ(ids.size(), intervals.size());
}

TEST(SpanSpaceStripingTest, IsDeterministicWhateverTheInputOrder) {
  auto intervals = RandomIntervals(500, 20, 2);
  const auto first = StripeIntervals(intervals, 4);
  std::reverse(intervals.begin(), intervals.end());
  const auto second = StripeIntervals(intervals, 4);
  for (int r = 0; r < 4; ++r) {
    ASSERT_EQ(first[r].size(), second[r].size());
    for (size_t i = 0; i < first[r].size(); ++i) EXPECT_EQ(first[r][i].id, second[r][i].id);
  }
}

TEST(SpanSpaceStripingTest, BoundHoldsForEveryIsovalueOnRandomIntervals) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    for (size_t n : {1, 7, 100, 2000}) {
      const auto intervals = RandomIntervals(n, 3 + static_cast<int>(seed) * 11, seed);
      for (int p : {1, 2, 3, 4, 8, 16}) ExpectBalanced(intervals, p, /*paper_bound=*/false);
    }
  }
}

TEST(SpanSpaceStripingTest, FewerMetacellsThanPartitionsLeavesSomeEmpty) {
  const auto parts = StripeIntervals(RandomIntervals(3, 5, 9), 8);
  ASSERT_EQ(parts.size(), 8u);
  for (int r = 0; r < 8; ++r) EXPECT_EQ(parts[r].size(), r < 3 ? 1u : 0u);
}

std::vector<MetacellInterval> VolumeIntervals(VolumeSource* source, int m) {
  const MetacellGrid grid(source->info().dims, m);
  const ScalarType type = source->info().type;
  std::vector<MetacellInterval> out;
  const Status s = ForEachMetacellLayer(source, grid, nullptr, [&](int64_t, const char* records, size_t count) {
    for (size_t i = 0; i < count; ++i) {
      const char* r = records + i * grid.RecordBytes(type);
      if (!IsConstantRecord(r, type)) out.push_back(RecordInterval(r, type));
    }
    return Status::Ok();
  });
  EXPECT_TRUE(s.ok()) << s.message();
  return out;
}

TEST(SpanSpaceStripingTest, PaperBoundHoldsOnSyntheticVolumes) {
  for (const char* kind : {"rmi", "sphere", "marschner-lobb"}) {
    SCOPED_TRACE(kind);
    auto source = MakeProceduralSource(ProceduralSpec{.kind = kind, .dims = {96, 96, 96}, .timestep = 100});
    ASSERT_TRUE(source.ok()) << source.status().message();
    const auto intervals = VolumeIntervals(source->get(), 4);
    ASSERT_GT(intervals.size(), 1000u);
    for (int p : {2, 4, 8, 16}) ExpectBalanced(intervals, p, /*paper_bound=*/true);
  }
}

TEST(SpanSpaceStripingTest, PaperBoundHoldsOnRealVolumes) {
  const auto root = voxstore::testing::SharedDataDir();
  if (!root) GTEST_SKIP() << "shared data folder not found (set VOXSTORE_SHARED_DATA)";
  for (const char* file : {"/neghip/neghip_64x64x64_uint8.raw.zst", "/walnut_ct/walnut_128x96x114_uint16.raw.zst"}) {
    SCOPED_TRACE(file);
    auto source = OpenVolumeSource(DefaultFileSystem(), SourceSpec{.path = *root + file});
    ASSERT_TRUE(source.ok()) << source.status().message();
    const auto intervals = VolumeIntervals(source->get(), 4);
    for (int p : {2, 4, 8, 16}) ExpectBalanced(intervals, p, /*paper_bound=*/true);
  }
}

}  // namespace
}  // namespace voxstore::index
