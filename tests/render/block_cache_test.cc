#include "render/block_cache.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "render/block_source.h"
#include "tests/render/test_volumes.h"

namespace voxstore::render {
namespace {

class BlockCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::ArrayVolumeSource<uint8_t> volume(dims_, testing::WavyField(dims_));
    const int sizes[] = {4};
    ASSERT_TRUE(BuildBlockDirectory(fs_.get(), "vol", &volume, sizes).ok());
    source_ = OpenBlockDirectory(fs_.get(), "vol", 4).value();
    volume_ = std::make_unique<testing::ArrayVolumeSource<uint8_t>>(dims_, testing::WavyField(dims_));
  }
  void ExpectBlockMatchesVolume(const CachedBlock& block) {
    const BlockGrid& g = source_->grid();
    auto o = g.Origin(block.id);
    for (int z = 0; z <= 4; ++z)
      for (int y = 0; y <= 4; ++y)
        for (int x = 0; x <= 4; ++x)
          ASSERT_EQ(block.values[x + 5 * (y + 5 * z)],
                    volume_->At(std::min<int64_t>(o[0] + x, dims_.x - 1), std::min<int64_t>(o[1] + y, dims_.y - 1),
                                std::min<int64_t>(o[2] + z, dims_.z - 1)));
  }

  Dims dims_{21, 17, 13};
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::unique_ptr<BlockSource> source_;
  std::unique_ptr<testing::ArrayVolumeSource<uint8_t>> volume_;
};

TEST_F(BlockCacheTest, KeepsWithinItsBudgetAndCountsHitsAndMisses) {
  BlockCache probe(source_.get(), 0);
  BlockCache cache(source_.get(), 5 * probe.BlockBytes());
  for (uint32_t id = 0; id < 10; ++id) {
    auto block = cache.Get(id);
    ASSERT_TRUE(block.ok());
    EXPECT_EQ((*block)->id, id);
    ExpectBlockMatchesVolume(**block);
    EXPECT_LE(cache.resident_bytes(), cache.budget_bytes());
  }
  EXPECT_EQ(cache.stats().misses, 10);
  EXPECT_EQ(cache.stats().evictions, 5);
  ASSERT_TRUE(cache.Get(9).ok());  // still resident
  ASSERT_TRUE(cache.Get(0).ok());  // evicted: read again
  EXPECT_EQ(cache.stats().hits, 1);
  EXPECT_EQ(cache.stats().misses, 11);
}

TEST_F(BlockCacheTest, CountsTheBlocksAliveWhereverTheyAreHeld) {
  BlockCache probe(source_.get(), 0);
  const size_t one = probe.BlockBytes();
  BlockCache cache(source_.get(), 2 * one);
  std::vector<std::shared_ptr<const CachedBlock>> held;
  for (uint32_t id = 0; id < 5; ++id) held.push_back(cache.Get(id).value());
  // Two cached, all five alive: three are evicted but held here.
  EXPECT_EQ(cache.resident_bytes(), 2 * one);
  EXPECT_EQ(cache.live_bytes(), 5 * one);
  held.clear();
  EXPECT_EQ(cache.live_bytes(), 2 * one);
  EXPECT_EQ(cache.peak_live_bytes(), 5 * one);
  cache.ResetPeakLiveBytes();
  EXPECT_EQ(cache.peak_live_bytes(), 2 * one);
  ASSERT_TRUE(cache.Get(7).ok());  // loaded, then one older block evicted and freed
  EXPECT_EQ(cache.live_bytes(), 2 * one);
  EXPECT_EQ(cache.peak_live_bytes(), 3 * one);
}

TEST_F(BlockCacheTest, ServesManyThreadsAtOnce) {
  BlockCache probe(source_.get(), 0);
  BlockCache cache(source_.get(), 7 * probe.BlockBytes());
  const uint32_t total = static_cast<uint32_t>(source_->grid().total());
  std::vector<std::thread> pool;
  std::atomic<int> failures{0};
  for (int t = 0; t < 4; ++t) {
    pool.emplace_back([&, t] {
      for (uint32_t n = 0; n < 200; ++n) {
        const uint32_t id = (n * 7 + t * 13) % total;
        auto block = cache.Get(id);
        if (!block.ok() || (*block)->id != id || (*block)->values.size() != 125) ++failures;
      }
    });
  }
  for (auto& th : pool) th.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_LE(cache.resident_bytes(), cache.budget_bytes());
}

TEST_F(BlockCacheTest, PrefetchLoadsInOrderUntilTheBudgetIsReached) {
  BlockCache probe(source_.get(), 0);
  BlockCache cache(source_.get(), 4 * probe.BlockBytes());
  cache.Prefetch({3, 1, 4, 5, 9, 2, 6});
  cache.WaitForPrefetch();
  EXPECT_EQ(cache.stats().prefetched, 4);
  EXPECT_EQ(cache.stats().evictions, 0);
  for (uint32_t id : {3u, 1u, 4u, 5u}) ASSERT_TRUE(cache.Get(id).ok());
  EXPECT_EQ(cache.stats().hits, 4);
  EXPECT_EQ(cache.stats().misses, 0);
}

TEST_F(BlockCacheTest, ReportsACorruptBlockInOneLine) {
  auto reader = BlockFileReader::Open(fs_.get(), "vol/blocks4.vxb").value();
  const uint64_t offset = reader->entry(2).payload_offset;
  ASSERT_NE(offset, 0u);
  std::string data = ReadFileToString(fs_.get(), "vol/blocks4.vxb").value();
  data[offset + 3] ^= 0x55;
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), "vol/blocks4.vxb", data).ok());
  auto source = OpenBlockDirectory(fs_.get(), "vol", 4).value();
  BlockCache cache(source.get(), 1 << 20);
  auto block = cache.Get(2);
  ASSERT_FALSE(block.ok());
  EXPECT_EQ(block.status().message(), "vol/blocks4.vxb: block 2 (2,0,0) checksum mismatch");
  EXPECT_TRUE(cache.Get(1).ok());
}

}  // namespace
}  // namespace voxstore::render
