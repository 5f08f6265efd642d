// MetacellMap (index/spatial/metacell_map.h): what is written is what is read — every metacell's
// range, the BONO tree over them and each held metacell's record — and every damaged byte or a
// truncation is one line naming the file.
#include "index/spatial/metacell_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace voxstore::index {
namespace {

struct MapCase {
  MetacellGrid grid{{45, 30, 20}, 8};  // 6 x 4 x 3 metacells, partial at the +faces
  std::vector<ValueRange> ranges;
  std::vector<uint32_t> order;   // record r holds metacell order[r]
  std::vector<char> sub_blocks;  // of every non-constant metacell, id order (uint8 or uint16 samples)
  std::vector<std::vector<ValueRange>> sub_ranges;  // the same, decoded, by id
};

// Every third metacell constant; half of the others held by this file, in a shuffled order.
template <typename T>
MapCase MakeCase() {
  MapCase c;
  std::mt19937 rng(11);
  c.sub_ranges.resize(c.grid.total());
  for (uint32_t id = 0; id < c.grid.total(); ++id) {
    const float lo = static_cast<float>(rng() % 200);
    c.ranges.push_back(id % 3 == 0 ? ValueRange{lo, lo}
                                   : ValueRange{lo, lo + 1 + static_cast<float>(rng() % 50)});
    if (id % 3 != 0) {
      for (int s = 0; s < SubBlockCount(8); ++s) {
        const ValueRange r{lo + static_cast<float>(s % 3), lo + 3 + static_cast<float>(s % 5)};
        c.sub_ranges[id].push_back(r);
        c.sub_blocks.resize(c.sub_blocks.size() + 2 * sizeof(T));
        StoreRangeLE<T>(r, c.sub_blocks.data() + c.sub_blocks.size() - 2 * sizeof(T));
      }
      if (rng() % 2 == 0) c.order.push_back(id);
    }
  }
  std::shuffle(c.order.begin(), c.order.end(), rng);
  return c;
}

TEST(MetacellMapTest, ReadsBackRangesTreeAndRecordLocations) {
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    auto fs = NewMemoryFileSystem();
    const MapCase c = MakeCase<uint8_t>();
    auto written = MetacellMap::Write(fs.get(), "map", c.grid, ScalarType::kUint8, c.ranges, c.order,
                                      c.sub_blocks, compression);
    ASSERT_TRUE(written.ok()) << written.status().message();
    EXPECT_FALSE(fs->FileExists("map.tmp"));
    auto map = MetacellMap::Open(fs.get(), "map", c.grid, ScalarType::kUint8);
    ASSERT_TRUE(map.ok()) << map.status().message();
    EXPECT_EQ((*map)->held(), c.order.size());
    EXPECT_EQ((*map)->summary().file_bytes, written->file_bytes);
    std::vector<std::optional<uint64_t>> expected(c.ranges.size());
    for (size_t r = 0; r < c.order.size(); ++r) expected[c.order[r]] = r;
    for (uint32_t id = 0; id < c.ranges.size(); ++id) {
      EXPECT_EQ((*map)->range(id), c.ranges[id]) << id;
      EXPECT_EQ((*map)->RecordOf(id), expected[id]) << id;
      for (int s = 0; s < SubBlockCount(8); ++s) {
        EXPECT_EQ((*map)->SubBlockRange(id, s), expected[id] ? c.sub_ranges[id][s] : c.ranges[id])
            << id << " " << s;
      }
    }
    const BonoTree rebuilt = BonoTree::Build(c.grid.counts(), c.ranges);
    ASSERT_EQ((*map)->bono().nodes().size(), rebuilt.nodes().size());
    for (size_t n = 0; n < rebuilt.nodes().size(); ++n)
      EXPECT_EQ((*map)->bono().nodes()[n].range, rebuilt.nodes()[n].range);
  }
}

TEST(MetacellMapTest, DamageAndTruncationAreOneLineNamingTheFile) {
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    auto fs = NewMemoryFileSystem();
    const MapCase c = MakeCase<uint16_t>();
    ASSERT_TRUE(MetacellMap::Write(fs.get(), "map", c.grid, ScalarType::kUint16, c.ranges, c.order,
                                   c.sub_blocks, compression)
                    .ok());
    auto good = ReadFileToString(fs.get(), "map");
    ASSERT_TRUE(good.ok());
    for (size_t at = 0; at < good->size(); at += 7) {
      std::string bad = *good;
      bad[at] = static_cast<char>(bad[at] ^ 0x20);
      ASSERT_TRUE(WriteFileAtomically(fs.get(), "bad", bad).ok());
      auto map = MetacellMap::Open(fs.get(), "bad", c.grid, ScalarType::kUint16);
      ASSERT_FALSE(map.ok()) << "byte " << at;
      EXPECT_EQ(map.status().message().rfind("bad: ", 0), 0u) << map.status().message();
      EXPECT_EQ(map.status().message().find('\n'), std::string::npos);
    }
    for (size_t size : {size_t{0}, size_t{40}, good->size() - 1}) {
      ASSERT_TRUE(WriteFileAtomically(fs.get(), "short", good->substr(0, size)).ok());
      EXPECT_FALSE(MetacellMap::Open(fs.get(), "short", c.grid, ScalarType::kUint16).ok()) << size;
    }
    // A map of another grid or type.
    EXPECT_FALSE(MetacellMap::Open(fs.get(), "map", MetacellGrid({45, 30, 30}, 8), ScalarType::kUint16).ok());
    EXPECT_FALSE(MetacellMap::Open(fs.get(), "map", c.grid, ScalarType::kUint8).ok());
  }
}

}  // namespace
}  // namespace voxstore::index
