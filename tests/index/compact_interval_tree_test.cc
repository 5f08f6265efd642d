#include "index/compact_interval_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"
#include "tests/index/test_intervals.h"

namespace voxstore::index {
namespace {

constexpr ScalarType kTypes[] = {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16, ScalarType::kFloat32};

// Oracle: the ids of the intervals with vmin < lambda <= vmax, increasing.
std::vector<uint32_t> BruteForceActive(const std::vector<MetacellInterval>& intervals, double lambda) {
  std::vector<uint32_t> ids;
  for (const MetacellInterval& iv : intervals) {
    if (iv.vmin < lambda && lambda <= iv.vmax) ids.push_back(iv.id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

class IntervalsById {
 public:
  explicit IntervalsById(const std::vector<MetacellInterval>& intervals) {
    for (const MetacellInterval& iv : intervals) {
      if (iv.id >= by_id_.size()) by_id_.resize(iv.id + 1);
      by_id_[iv.id] = iv;
    }
  }
  const MetacellInterval& operator[](uint32_t id) const { return by_id_[id]; }

 private:
  std::vector<MetacellInterval> by_id_;
};

// Reads the query's ranges the way the query engine does (records in RecordOrder(), prefix ranges
// cut at the first vmin >= lambda) and checks every promise of BrickRange on the way (a bounded
// prefix: active outside its last chunk).
std::vector<uint32_t> ReadRanges(const CompactIntervalTree& tree, const IntervalsById& by_id, double lambda,
                                 const std::vector<BrickRange>& ranges) {
  const std::vector<uint32_t>& order = tree.RecordOrder();
  std::vector<uint32_t> ids;
  uint64_t previous_end = 0;
  const uint64_t per_chunk = tree.records_per_chunk();
  for (const BrickRange& r : ranges) {
    EXPECT_EQ(r.bounded, r.prefix_only && per_chunk != 0);
    const uint64_t last_chunk = r.bounded ? (r.first_record + r.record_count - 1) / per_chunk * per_chunk : 0;
    EXPECT_GE(r.first_record, previous_end) << "ranges out of order or overlapping";
    EXPECT_GT(r.record_count, 0u);
    EXPECT_LE(r.first_record + r.record_count, order.size());
    previous_end = r.first_record + r.record_count;
    bool cut = false;
    for (uint64_t k = r.first_record; k < r.first_record + r.record_count && k < order.size(); ++k) {
      const MetacellInterval& iv = by_id[order[k]];
      EXPECT_GE(iv.vmax, r.vmax);
      EXPECT_GE(iv.vmin, r.smallest_vmin);
      const bool active = iv.vmin < lambda && lambda <= iv.vmax;
      if (!r.prefix_only) {
        EXPECT_TRUE(active) << "whole range holds inactive metacell " << iv.id;
      } else if (k == r.first_record || k < last_chunk) {
        EXPECT_TRUE(active) << "prefix range without an active metacell at record " << k;
      }
      if (r.prefix_only && !(iv.vmin < lambda)) cut = true;
      if (cut) {
        EXPECT_FALSE(active) << "active metacell " << iv.id << " after the prefix cut";
        continue;
      }
      ids.push_back(iv.id);
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<double> Isovalues(const std::vector<MetacellInterval>& intervals, const CompactIntervalTree& tree,
                              ScalarType type, uint32_t seed) {
  std::vector<double> out;
  for (const MetacellInterval& iv : intervals) {
    for (double v : {iv.vmin, iv.vmax}) {
      out.push_back(v);
      out.push_back(std::nextafter(v, -INFINITY));
      out.push_back(std::nextafter(v, INFINITY));
    }
  }
  for (const auto& node : tree.nodes()) out.push_back(node.split);
  if (type == ScalarType::kUint8) {
    for (int v = -1; v <= 256; ++v) {
      out.push_back(v);
      out.push_back(v + 0.5);
    }
  }
  const auto [lo, hi] = testing::SyntheticRange(type);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> any(lo - 1, hi + 1);
  for (int i = 0; i < 300; ++i) out.push_back(any(rng));
  out.insert(out.end(), {ScalarTypeLowest(type), ScalarTypeMax(type), -INFINITY, INFINITY});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void CheckQueries(const CompactIntervalTree& tree, const std::vector<MetacellInterval>& intervals,
                  const std::vector<double>& isovalues) {
  const IntervalsById by_id(intervals);
  std::vector<BrickRange> ranges;
  for (double lambda : isovalues) {
    SCOPED_TRACE("lambda = " + std::to_string(lambda));
    tree.Query(lambda, &ranges);
    ASSERT_EQ(ReadRanges(tree, by_id, lambda, ranges), BruteForceActive(intervals, lambda));
  }
  tree.Query(std::numeric_limits<double>::quiet_NaN(), &ranges);
  EXPECT_TRUE(ranges.empty());
}

// Lower median of the distinct endpoints of `subtree` (the documented split rule).
double LowerMedian(const std::vector<MetacellInterval>& subtree) {
  std::set<double> values;
  for (const MetacellInterval& iv : subtree) values.insert({iv.vmin, iv.vmax});
  return *std::next(values.begin(), static_cast<long>((values.size() - 1) / 2));
}

// Checks node `at` and its subtree; returns the subtree's intervals.
std::vector<MetacellInterval> CheckSubtree(const CompactIntervalTree& tree, const IntervalsById& by_id, int64_t at,
                                           uint64_t* next_entry, uint64_t* next_record) {
  const auto& node = tree.nodes()[static_cast<size_t>(at)];
  const std::vector<uint32_t>& order = tree.RecordOrder();
  EXPECT_EQ(node.first_entry, *next_entry) << "entries not node-contiguous in pre-order";
  EXPECT_GT(node.entry_count, 0u);
  std::vector<MetacellInterval> subtree;
  for (uint64_t e = node.first_entry; e < node.first_entry + node.entry_count; ++e) {
    const auto& entry = tree.entries()[e];
    if (e > node.first_entry) {
      EXPECT_LT(entry.vmax, tree.entries()[e - 1].vmax) << "bricks not in decreasing vmax";
    }
    EXPECT_EQ(entry.position, *next_record);
    for (uint64_t k = entry.position; k < entry.position + entry.count; ++k) {
      const MetacellInterval& iv = by_id[order[k]];
      EXPECT_EQ(iv.vmax, entry.vmax);
      EXPECT_TRUE(iv.vmin <= node.split && node.split <= iv.vmax);
      if (k == entry.position) {
        EXPECT_EQ(iv.vmin, entry.smallest_vmin);
      } else {
        const MetacellInterval& prev = by_id[order[k - 1]];
        EXPECT_TRUE(prev.vmin < iv.vmin || (prev.vmin == iv.vmin && prev.id < iv.id)) << "brick not in increasing vmin";
      }
      subtree.push_back(iv);
    }
    *next_record += entry.count;
  }
  *next_entry += node.entry_count;
  for (const int64_t child : {node.left, node.right}) {
    if (child < 0) continue;
    if (child == node.left) {
      EXPECT_EQ(child, at + 1) << "not pre-order";
    }
    const std::vector<MetacellInterval> below = CheckSubtree(tree, by_id, child, next_entry, next_record);
    for (const MetacellInterval& iv : below) {
      EXPECT_TRUE(child == node.left ? iv.vmax < node.split : iv.vmin > node.split);
    }
    subtree.insert(subtree.end(), below.begin(), below.end());
  }
  EXPECT_EQ(node.split, LowerMedian(subtree));
  return subtree;
}

void CheckLayoutAndStats(const CompactIntervalTree& tree, const std::vector<MetacellInterval>& intervals) {
  std::vector<uint32_t> ids, order = tree.RecordOrder();
  for (const MetacellInterval& iv : intervals) ids.push_back(iv.id);
  std::sort(ids.begin(), ids.end());
  std::sort(order.begin(), order.end());
  ASSERT_EQ(order, ids) << "RecordOrder is not a permutation of the ids";
  uint64_t next_entry = 0, next_record = 0;
  if (!tree.nodes().empty()) CheckSubtree(tree, IntervalsById(intervals), 0, &next_entry, &next_record);
  EXPECT_EQ(next_entry, tree.entries().size());
  EXPECT_EQ(next_record, intervals.size());

  std::set<std::pair<double, double>> pairs;
  std::set<double> endpoints;
  for (const MetacellInterval& iv : intervals) {
    pairs.insert({iv.vmin, iv.vmax});
    endpoints.insert({iv.vmin, iv.vmax});
  }
  const CompactIntervalTreeStats s = tree.stats();
  EXPECT_EQ(s.nodes, tree.nodes().size());
  EXPECT_EQ(s.entries, tree.entries().size());
  EXPECT_EQ(s.records, intervals.size());
  EXPECT_EQ(s.distinct_intervals, pairs.size());
  EXPECT_EQ(s.distinct_endpoints, endpoints.size());
  EXPECT_EQ(s.serialized_bytes, tree.Serialize().size());
}

void CheckRoundTrip(const CompactIntervalTree& tree, const std::vector<double>& isovalues) {
  const std::string bytes = tree.Serialize();
  Result<CompactIntervalTree> back = CompactIntervalTree::Deserialize(bytes, tree.type(), "t0000/index");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->nodes().size(), tree.nodes().size());
  for (size_t i = 0; i < tree.nodes().size(); ++i) {
    const auto &a = tree.nodes()[i], &b = back->nodes()[i];
    EXPECT_TRUE(a.split == b.split && a.left == b.left && a.right == b.right && a.first_entry == b.first_entry &&
                a.entry_count == b.entry_count) << "node " << i;
  }
  ASSERT_EQ(back->entries().size(), tree.entries().size());
  for (size_t i = 0; i < tree.entries().size(); ++i) {
    const auto &a = tree.entries()[i], &b = back->entries()[i];
    EXPECT_TRUE(a.vmax == b.vmax && a.smallest_vmin == b.smallest_vmin && a.position == b.position &&
                a.count == b.count && a.first_boundary == b.first_boundary) << "entry " << i;
  }
  EXPECT_EQ(back->records_per_chunk(), tree.records_per_chunk());
  EXPECT_EQ(back->boundary_vmins(), tree.boundary_vmins());
  EXPECT_EQ(back->record_count(), tree.record_count());
  const CompactIntervalTreeStats s = tree.stats(), t = back->stats();
  EXPECT_EQ(t.distinct_intervals, s.distinct_intervals);
  EXPECT_EQ(t.distinct_endpoints, s.distinct_endpoints);
  EXPECT_EQ(back->Serialize(), bytes);
  std::vector<BrickRange> want, got;
  for (double lambda : isovalues) {
    tree.Query(lambda, &want);
    back->Query(lambda, &got);
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) {
      EXPECT_TRUE(got[i].first_record == want[i].first_record && got[i].record_count == want[i].record_count &&
                  got[i].prefix_only == want[i].prefix_only && got[i].bounded == want[i].bounded);
    }
  }
}

// Without a chunk summary and with summaries for chunks of 1, 3 and 16 records.
void CheckEverything(const std::vector<MetacellInterval>& intervals, ScalarType type, uint32_t seed) {
  for (uint32_t per_chunk : {0u, 1u, 3u, 16u}) {
    SCOPED_TRACE("records per chunk " + std::to_string(per_chunk));
    const CompactIntervalTree tree = CompactIntervalTree::Build(intervals, type, per_chunk);
    CheckLayoutAndStats(tree, intervals);
    const std::vector<double> isovalues = Isovalues(intervals, tree, type, seed);
    CheckQueries(tree, intervals, isovalues);
    CheckRoundTrip(tree, isovalues);
  }
}

TEST(CompactIntervalTreeTest, HandBuiltExample) {
  // Endpoints {0,1,2,3,4,5,6,9}: the root splits at the lower median 3 and keeps [1,5], [3,5], [2,4].
  const std::vector<MetacellInterval> intervals = {{1, 5, 0}, {3, 5, 1}, {2, 4, 2}, {0, 1, 3}, {6, 9, 4}};
  const CompactIntervalTree tree = CompactIntervalTree::Build(intervals, ScalarType::kUint8);
  ASSERT_EQ(tree.nodes().size(), 3u);
  EXPECT_EQ(tree.nodes()[0].split, 3);
  EXPECT_EQ(tree.nodes()[1].split, 0);  // left: {0, 1}
  EXPECT_EQ(tree.nodes()[2].split, 6);  // right: {6, 9}
  EXPECT_EQ(tree.RecordOrder(), (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(tree.Serialize().size(), 36u + 3 * 6 + 4 * 6 + 8);
  auto ranges = [&](double lambda) {
    std::vector<BrickRange> out;
    tree.Query(lambda, &out);
    std::vector<std::tuple<uint64_t, uint64_t, bool>> t;
    for (const BrickRange& r : out) t.emplace_back(r.first_record, r.record_count, r.prefix_only);
    return t;
  };
  using R = std::vector<std::tuple<uint64_t, uint64_t, bool>>;
  EXPECT_EQ(ranges(3), (R{{0, 2, true}, {2, 1, true}}));  // λ == split: case 2, and the walk stops
  EXPECT_EQ(ranges(4.5), (R{{0, 2, false}}));              // case 1: only the vmax = 5 brick
  EXPECT_EQ(ranges(4), (R{{0, 3, false}}));                // case 1: both bricks, merged
  EXPECT_EQ(ranges(1), (R{{3, 1, false}}));                // [0,1] active, [1,5] not (vmin < λ is strict)
  EXPECT_EQ(ranges(0), R{});
  EXPECT_EQ(ranges(9), (R{{4, 1, false}}));
  EXPECT_EQ(ranges(9.5), R{});
}

TEST(CompactIntervalTreeTest, EmptyTreeAnswersNothingAndRoundTrips) {
  const CompactIntervalTree tree = CompactIntervalTree::Build({}, ScalarType::kInt16);
  std::vector<BrickRange> ranges;
  tree.Query(0, &ranges);
  EXPECT_TRUE(ranges.empty());
  EXPECT_EQ(tree.stats().nodes, 0u);
  CheckRoundTrip(tree, {0.0, 1.0});
}

TEST(CompactIntervalTreeTest, ExactOnVolumesOfEveryTypeAndOddSize) {
  uint32_t seed = 1;
  for (ScalarType type : kTypes) {
    const auto [lo, hi] = testing::SyntheticRange(type);
    for (auto [dims, m] : {std::pair{Dims{41, 37, 29}, 4}, std::pair{Dims{23, 19, 31}, 8}, std::pair{Dims{35, 18, 40}, 16}}) {
      SCOPED_TRACE(std::string(ScalarTypeName(type)) + " " + DimsToString(dims) + " m=" + std::to_string(m));
      const VolumeInfo info{dims, type};
      const auto intervals = testing::StoredIntervals(info, testing::SyntheticVolume(dims, type, ++seed, lo, hi), m);
      ASSERT_FALSE(intervals.empty());
      CheckEverything(intervals, type, seed);
    }
  }
}

TEST(CompactIntervalTreeTest, ExactOnRandomIntervalsWithManyTies) {
  for (auto [count, range] : {std::pair{1, 1}, std::pair{2, 0}, std::pair{50, 3}, std::pair{400, 20}, std::pair{3000, 255}}) {
    SCOPED_TRACE(std::to_string(count) + " intervals in [0, " + std::to_string(range) + "]");
    CheckEverything(testing::RandomIntervals(count, range, static_cast<uint32_t>(count)), ScalarType::kUint8, 7);
  }
}

TEST(CompactIntervalTreeTest, OneByteIndexStaysSmall) {
  // §4.5: with one-byte samples there are at most 256 distinct endpoints, so the index is tiny
  // however many metacells there are.
  const auto intervals = testing::RandomIntervals(200000, 255, 3);
  const CompactIntervalTree tree = CompactIntervalTree::Build(intervals, ScalarType::kUint8);
  const CompactIntervalTreeStats s = tree.stats();
  EXPECT_EQ(s.distinct_endpoints, 256u);
  EXPECT_LE(s.nodes, 256u);
  EXPECT_LE(s.entries, 9 * 128 + s.nodes);  // <= n/2 + (nodes of the level) entries per level, <= 9 levels
  EXPECT_EQ(s.serialized_bytes, 44 + 6 * (s.nodes + s.entries));
}

// Rewrites the footer checksum so that damage reaches the structural checks.
void Reseal(std::string* bytes) {
  StoreLE<uint64_t>(bytes->data() + bytes->size() - 8, Checksum64(bytes->data(), bytes->size() - 8));
}

TEST(CompactIntervalTreeTest, DeserializeRejectsDamagedBytes) {
  const auto intervals = testing::RandomIntervals(300, 40, 11);
  for (ScalarType type : {ScalarType::kUint8, ScalarType::kFloat32}) {
    SCOPED_TRACE(ScalarTypeName(type));
    const std::string bytes = CompactIntervalTree::Build(intervals, type, 3).Serialize();
    for (size_t n = 0; n < bytes.size(); ++n) {
      Result<CompactIntervalTree> r = CompactIntervalTree::Deserialize(bytes.substr(0, n), type, "t0001/index");
      ASSERT_FALSE(r.ok()) << "truncated to " << n;
      EXPECT_EQ(r.status().message().rfind("t0001/index: ", 0), 0u) << r.status().message();
      EXPECT_EQ(r.status().message().find('\n'), std::string::npos);
    }
    EXPECT_FALSE(CompactIntervalTree::Deserialize(bytes + '\0', type, "x").ok());
    for (size_t bit = 0; bit < bytes.size() * 8; ++bit) {
      std::string flipped = bytes;
      flipped[bit / 8] = static_cast<char>(flipped[bit / 8] ^ (1 << (bit % 8)));
      ASSERT_FALSE(CompactIntervalTree::Deserialize(flipped, type, "x").ok()) << "bit " << bit;
    }
    const Result<CompactIntervalTree> wrong = CompactIntervalTree::Deserialize(bytes, ScalarType::kInt16, "x");
    EXPECT_EQ(wrong.status().code(), Status::Code::kInvalidArgument);
  }
}

TEST(CompactIntervalTreeTest, DeserializeChecksStructureBehindTheChecksum) {
  const auto intervals = testing::RandomIntervals(300, 40, 12);
  const std::string bytes = CompactIntervalTree::Build(intervals, ScalarType::kUint8).Serialize();
  std::string flags = bytes;
  flags[36 + 1] = static_cast<char>(0xff);  // the root's child flags (after its one-byte split)
  Reseal(&flags);
  const Result<CompactIntervalTree> r = CompactIntervalTree::Deserialize(flags, ScalarType::kUint8, "idx");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("child flags"), std::string::npos) << r.status().message();

  // Random damage with a valid checksum: never a crash; what parses still answers queries in range.
  std::mt19937 rng(5);
  int rejected = 0;
  std::vector<BrickRange> ranges;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string damaged = bytes;
    for (int k = 0; k < 1 + trial % 4; ++k) {
      damaged[std::uniform_int_distribution<size_t>(4, bytes.size() - 9)(rng)] = static_cast<char>(rng());
    }
    Reseal(&damaged);
    Result<CompactIntervalTree> t = CompactIntervalTree::Deserialize(damaged, ScalarType::kUint8, "idx");
    if (!t.ok()) {
      ++rejected;
      continue;
    }
    for (double lambda = -1; lambda <= 42; lambda += 0.5) {
      t->Query(lambda, &ranges);
      for (const BrickRange& b : ranges) EXPECT_LE(b.first_record + b.record_count, t->record_count());
    }
  }
  EXPECT_GT(rejected, 1000);
}

TEST(CompactIntervalTreeTest, ChunkSummaryCutsEachPrefixToTheChunkOfItsLastActiveRecord) {
  // The root (split 200) keeps everything; its first brick (vmax 255) holds ten records with vmin
  // 0..9 at positions 0..9, then come one-record bricks [9, 209] .. [9, 200]. Chunks of 4 records:
  // the summary holds the vmins at positions 4 and 8.
  std::vector<MetacellInterval> intervals;
  for (uint32_t i = 0; i < 10; ++i) intervals.push_back({static_cast<double>(i), 255, i});
  for (uint32_t j = 0; j < 10; ++j) intervals.push_back({9, 200.0 + j, 10 + j});
  const CompactIntervalTree tree = CompactIntervalTree::Build(intervals, ScalarType::kUint8, 4);
  EXPECT_EQ(tree.boundary_vmins(), (std::vector<double>{4, 8}));
  auto count = [&](double lambda) {
    std::vector<BrickRange> out;
    tree.Query(lambda, &out);
    EXPECT_EQ(out.size(), 1u);
    EXPECT_TRUE(out[0].prefix_only && out[0].bounded);
    return out[0].record_count;
  };
  EXPECT_EQ(count(1), 4u);   // active: record 0, in chunk 0
  EXPECT_EQ(count(4), 4u);   // records 0..3
  EXPECT_EQ(count(4.5), 8u); // records 0..4: chunk 1 starts below λ
  EXPECT_EQ(count(9), 10u);  // records 0..8: up to the brick's end
}

TEST(CompactIntervalTreeTest, DeserializeRejectsAnUnsortedChunkSummary) {
  const auto intervals = testing::RandomIntervals(300, 40, 13);
  std::string bytes = CompactIntervalTree::Build(intervals, ScalarType::kUint8, 3).Serialize();
  bytes[bytes.size() - 9] = static_cast<char>(0xff);  // the last summary value, above every vmax
  Reseal(&bytes);
  const Result<CompactIntervalTree> r = CompactIntervalTree::Deserialize(bytes, ScalarType::kUint8, "t0002/index");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("t0002/index: compact interval tree chunk summary of brick ", 0), 0u)
      << r.status().message();
  EXPECT_EQ(r.status().message().find('\n'), std::string::npos);
}

TEST(CompactIntervalTreeTest, ReadsVersionOneBytesWithoutASummary) {
  // Version 1 is version 2 without the records-per-chunk field (and without a summary).
  const auto intervals = testing::RandomIntervals(400, 30, 14);
  const CompactIntervalTree tree = CompactIntervalTree::Build(intervals, ScalarType::kUint8);
  std::string v1 = tree.Serialize();
  v1.erase(32, 4);
  v1[4] = 1;
  Reseal(&v1);
  const Result<CompactIntervalTree> back = CompactIntervalTree::Deserialize(v1, ScalarType::kUint8, "old/index");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->records_per_chunk(), 0u);
  EXPECT_EQ(back->Serialize(), tree.Serialize());
  std::string v3 = tree.Serialize();
  v3[4] = 3;
  Reseal(&v3);
  const Result<CompactIntervalTree> newer = CompactIntervalTree::Deserialize(v3, ScalarType::kUint8, "new/index");
  ASSERT_FALSE(newer.ok());
  EXPECT_EQ(newer.status().message(), "new/index: compact interval tree version 3; expected 1 or 2");
}

}  // namespace
}  // namespace voxstore::index
