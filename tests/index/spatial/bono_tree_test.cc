#include "index/spatial/bono_tree.h"

#include "storage/base/checksum.h"
#include "storage/base/endian.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace voxstore::index {
namespace {

std::vector<ValueRange> RandomRanges(Dims g, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> v(0, 1000);
  std::vector<ValueRange> r(static_cast<size_t>(g.Voxels()));
  for (auto& x : r) {
    const int a = v(rng), b = v(rng);
    x = {static_cast<float>(std::min(a, b)), static_cast<float>(std::max(a, b))};
  }
  return r;
}

struct Visit {
  int leaves = 0;
  std::vector<int> seen;
};

// Walks the tree from `index` with the given origin, checking every node against brute force.
void Check(const BonoTree& t, const std::vector<ValueRange>& ranges, uint32_t index,
           std::array<int64_t, 3> o, int level, Visit* visit) {
  const BonoTree::Node& n = t.nodes()[index];
  ASSERT_EQ(n.level, level);
  const Dims& g = t.counts();
  const int64_t s = int64_t{1} << level;
  ValueRange brute;
  for (int64_t z = o[2]; z < std::min(o[2] + s, g.z); ++z)
    for (int64_t y = o[1]; y < std::min(o[1] + s, g.y); ++y)
      for (int64_t x = o[0]; x < std::min(o[0] + s, g.x); ++x) brute.Extend(ranges[x + g.x * (y + g.y * z)]);
  EXPECT_EQ(n.range, brute);
  if (n.leaf()) {
    ASSERT_EQ(level, 0);
    EXPECT_EQ(n.first, o[0] + g.x * (o[1] + g.y * o[2]));
    ++visit->seen[n.first];
    ++visit->leaves;
    return;
  }
  for (int c = 0; c < 8; ++c) {
    auto co = BonoTree::ChildOrigin(o, level, c);
    const bool inside = co[0] < g.x && co[1] < g.y && co[2] < g.z;
    ASSERT_EQ(inside, (n.child_mask >> c) & 1) << "octant " << c << " at level " << level;
    if (inside) Check(t, ranges, t.Child(n, c), co, level - 1, visit);
  }
}

// Nodes of the padded octree that cover at least one block: what a BONO tree allocates.
int64_t BruteNodeCount(Dims g, int root_level) {
  int64_t total = 0;
  for (int l = 0; l <= root_level; ++l) {
    const int64_t s = int64_t{1} << l;
    total += ((g.x + s - 1) / s) * ((g.y + s - 1) / s) * ((g.z + s - 1) / s);
  }
  return total;
}

TEST(BonoTreeTest, CoversEveryBlockOnceWithExactRanges) {
  for (Dims g : {Dims{1, 1, 1}, Dims{5, 3, 2}, Dims{8, 8, 8}, Dims{9, 1, 17}, Dims{13, 11, 7}}) {
    auto ranges = RandomRanges(g, static_cast<uint32_t>(g.Voxels()));
    BonoTree t = BonoTree::Build(g, ranges);
    Visit visit;
    visit.seen.assign(ranges.size(), 0);
    Check(t, ranges, 0, {0, 0, 0}, t.root_level(), &visit);
    EXPECT_EQ(visit.leaves, g.Voxels());
    for (int c : visit.seen) EXPECT_EQ(c, 1);
    EXPECT_EQ(static_cast<int64_t>(t.nodes().size()), BruteNodeCount(g, t.root_level())) << DimsToString(g);
  }
}

TEST(BonoTreeTest, SerializesToItsStatedSizeAndParsesBack) {
  const Dims g{6, 5, 4};
  auto ranges = RandomRanges(g, 7);
  BonoTree t = BonoTree::Build(g, ranges);
  std::string bytes = t.Serialize(ScalarType::kUint16);  // the ranges are integers in [0, 1000]
  EXPECT_EQ(bytes.size(), t.SerializedBytes(ScalarType::kUint16));
  EXPECT_EQ(bytes.size(), 48 + 4 * t.nodes().size() + 8);
  EXPECT_EQ(t.SerializedBytes(ScalarType::kUint8), 48 + 2 * t.nodes().size() + 8);
  auto parsed = BonoTree::Parse(bytes, "bono");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->counts(), g);
  ASSERT_EQ(parsed->nodes().size(), t.nodes().size());
  for (size_t i = 0; i < t.nodes().size(); ++i) {
    EXPECT_EQ(parsed->nodes()[i].range, t.nodes()[i].range);
    EXPECT_EQ(parsed->nodes()[i].first, t.nodes()[i].first);
    EXPECT_EQ(parsed->nodes()[i].child_mask, t.nodes()[i].child_mask);
    EXPECT_EQ(parsed->nodes()[i].level, t.nodes()[i].level);
  }
  bytes[60] ^= 1;
  EXPECT_EQ(BonoTree::Parse(bytes, "t0/bono").status().message(), "t0/bono: BONO tree checksum mismatch");
  EXPECT_FALSE(BonoTree::Parse(bytes.substr(0, 20), "t0/bono").ok());
}

// Found by the metacell map fuzzer: block counts whose product overflows int64 (and a node count
// that would overflow once scaled) are a one-line corruption, not undefined behaviour.
TEST(BonoTreeTest, RejectsBlockCountsThatOverflow) {
  const Dims g{2, 2, 2};
  const std::string good = BonoTree::Build(g, RandomRanges(g, 3)).Serialize(ScalarType::kUint16);
  const auto with = [&](int64_t x, int64_t y, int64_t z, uint64_t count) {
    std::string bytes = good;
    StoreLE<int64_t>(bytes.data() + 8, x);
    StoreLE<int64_t>(bytes.data() + 16, y);
    StoreLE<int64_t>(bytes.data() + 24, z);
    StoreLE<uint64_t>(bytes.data() + 32, count);
    StoreLE<uint64_t>(bytes.data() + bytes.size() - 8, Checksum64(bytes.data(), bytes.size() - 8));
    return BonoTree::Parse(bytes, "t0/bono").status();
  };
  const uint64_t nodes = (good.size() - 56) / 4;
  EXPECT_TRUE(with(2, 2, 2, nodes).ok());
  for (const Status& s : {with(int64_t{1} << 62, 2, 1, nodes), with(int64_t{1} << 31, int64_t{1} << 31, 2, nodes),
                          with(2, 2, 2, nodes + (uint64_t{1} << 62))}) {
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.message();
    EXPECT_NE(s.message().find("t0/bono: BONO tree header does not match"), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace voxstore::index
