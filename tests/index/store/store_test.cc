// The Store of the public API (voxstore/store.h) as a user of the library meets it: creating a store,
// ingesting, listing and describing steps, reading boxes back against the input itself, what `info`
// counts against a walk of the directory, verify finding damage, cancellation leaving nothing
// behind, and a step opened before a replace keeping its data.
#include "voxstore/store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "tests/support/memory_volume_source.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using testing::MemoryVolumeSource;

// A smooth field with a constant slab (metacells only the map holds), shifted by `phase`.
MemoryVolumeSource MakeVolume(Dims dims, double phase) {
  VolumeInfo info{dims, ScalarType::kUint16};
  std::vector<char> bytes(info.TotalBytes());
  auto* v = reinterpret_cast<uint16_t*>(bytes.data());
  for (int64_t z = 0; z < dims.z; ++z)
    for (int64_t y = 0; y < dims.y; ++y)
      for (int64_t x = 0; x < dims.x; ++x) {
        *v++ = z < 9 ? 700 : static_cast<uint16_t>(2000 + 1500 * std::sin(x * 0.21 + phase) * std::cos(y * 0.17 + z * 0.13));
      }
  return MemoryVolumeSource(info, std::move(bytes));
}

// Every voxel of `step`, read back through ReadBox.
std::vector<char> ReadAll(const Step& step) {
  const Dims& d = step.info().dims;
  auto box = step.ReadBox(VoxelBox{{0, 0, 0}, {d.x, d.y, d.z}});
  EXPECT_TRUE(box.ok()) << box.status().message();
  if (!box.ok()) return {};
  std::vector<char> out(static_cast<size_t>(step.info().TotalBytes()));
  EXPECT_TRUE((*box)->ReadSlices(0, d.z, out.data()).ok());
  return out;
}

// Bytes of every file under `dir`, by walking it (an independent count of what `info` reports).
uint64_t WalkBytes(FileSystem* fs, const std::string& dir) {
  uint64_t sum = 0;
  const auto names = fs->ListDir(dir);
  for (const std::string& name : *names) {
    const std::string path = JoinPath(dir, name);
    sum += fs->IsDirectory(path) ? WalkBytes(fs, path) : *fs->GetFileSize(path);
  }
  return sum;
}

class StoreTest : public ::testing::Test {
 protected:
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  const Dims dims_{37, 29, 41};
};

TEST_F(StoreTest, ACreatedStoreHasNoStepsUntilItsFirstIngestFixesTheDataset) {
  auto store = Store::Create("s", fs_.get());
  ASSERT_TRUE(store.ok()) << store.status().message();
  EXPECT_TRUE((*store)->Timesteps()->empty());
  EXPECT_EQ((*store)->Describe().status().code(), Status::Code::kNotFound);
  EXPECT_EQ(Store::Open("s", fs_.get()).status().code(), Status::Code::kNotFound);

  MemoryVolumeSource volume = MakeVolume(dims_, 0);
  auto ingested = (*store)->Ingest(3, &volume, IngestOptions{});
  ASSERT_TRUE(ingested.ok()) << ingested.status().message();
  EXPECT_EQ(ingested->entry.timestep, 3);
  EXPECT_GT(ingested->entry.stats.metacells, 0u);
  EXPECT_EQ(*(*store)->Timesteps(), std::vector<int64_t>{3});
  auto description = (*store)->Describe();
  ASSERT_TRUE(description.ok());
  EXPECT_EQ(description->volume.dims, dims_);
  EXPECT_EQ(description->volume.type, ScalarType::kUint16);
  EXPECT_TRUE(Store::Open("s", fs_.get()).ok());
}

TEST_F(StoreTest, AnotherGridIsRefusedInOneLine) {
  auto store = Store::Create("s", fs_.get());
  MemoryVolumeSource volume = MakeVolume(dims_, 0), other = MakeVolume({20, 20, 20}, 0);
  ASSERT_TRUE((*store)->Ingest(0, &volume, IngestOptions{}).ok());
  const Status s = (*store)->Ingest(1, &other, IngestOptions{}).status();
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message().find('\n'), std::string::npos);
  EXPECT_NE(s.message().find("37x29x41"), std::string::npos) << s.message();
  EXPECT_EQ(*(*store)->Timesteps(), std::vector<int64_t>{0});
}

TEST_F(StoreTest, OpeningAStepThatIsNotThereNamesTheStepsThatAre) {
  auto store = Store::Create("s", fs_.get());
  MemoryVolumeSource volume = MakeVolume(dims_, 0);
  ASSERT_TRUE((*store)->Ingest(0, &volume, IngestOptions{}).ok());
  ASSERT_TRUE((*store)->Ingest(2, &volume, IngestOptions{}).ok());
  auto step = (*store)->OpenStep(1);
  EXPECT_EQ(step.status().code(), Status::Code::kNotFound);
  EXPECT_EQ(step.status().message(), "store s: no time step 1 (has 0, 2)");
  EXPECT_EQ((*store)->Info(1).status().message(), "store s: no time step 1 (has 0, 2)");
}

TEST_F(StoreTest, AStepReadsBackTheIngestedVoxelsInPlainAndPartitionedStores) {
  MemoryVolumeSource volume = MakeVolume(dims_, 0);
  for (int partitions : {1, 3}) {
    SCOPED_TRACE(partitions);
    const std::string dir = partitions == 1 ? "plain" : "partitioned";
    auto store = Store::Create(dir, fs_.get());
    IngestOptions options;
    options.partitions = partitions;
    options.compression = Compression::kZstd;
    auto ingested = (*store)->Ingest(0, &volume, options);
    ASSERT_TRUE(ingested.ok()) << ingested.status().message();
    EXPECT_EQ(ingested->partition_metacells.size(), partitions > 1 ? size_t(partitions) : 0u);
    auto step = (*store)->OpenStep(0);
    ASSERT_TRUE(step.ok()) << step.status().message();
    EXPECT_EQ((*step)->timestep(), 0);
    EXPECT_EQ((*step)->description().partitions, partitions);
    EXPECT_TRUE(ReadAll(**step) == volume.bytes());
  }
}

TEST_F(StoreTest, InfoCountsEveryByteTheStoreHoldsOnDisk) {
  auto store = Store::Create("s", fs_.get());
  MemoryVolumeSource volume = MakeVolume(dims_, 0);
  IngestOptions options;
  options.partitions = 2;
  ASSERT_TRUE((*store)->Ingest(0, &volume, options).ok());
  ASSERT_TRUE((*store)->Ingest(1, &volume, options).ok());
  auto info = (*store)->Info();
  ASSERT_TRUE(info.ok()) << info.status().message();
  EXPECT_EQ(info->store_bytes, WalkBytes(fs_.get(), "s"));
  ASSERT_EQ(info->steps.size(), 2u);
  EXPECT_EQ(info->partition_paths.size(), 2u);
  uint64_t steps = 0;
  for (const StepInfo& s : info->steps) {
    steps += s.bytes;
    EXPECT_EQ(s.partition_metacells.size(), 2u);
    EXPECT_EQ(s.partition_metacells[0] + s.partition_metacells[1], s.entry.stats.metacells);
  }
  EXPECT_EQ(info->store_bytes, steps + info->catalog_bytes);
  auto only = (*store)->Info(1);
  ASSERT_TRUE(only.ok());
  ASSERT_EQ(only->steps.size(), 1u);
  EXPECT_EQ(only->steps[0].entry.timestep, 1);
  EXPECT_EQ(only->store_bytes, info->store_bytes);
}

TEST_F(StoreTest, VerifyNamesTheBrickFileWithAFlippedByte) {
  auto store = Store::Create("s", fs_.get());
  MemoryVolumeSource volume = MakeVolume(dims_, 0);
  ASSERT_TRUE((*store)->Ingest(0, &volume, IngestOptions{}).ok());
  EXPECT_TRUE((*store)->Verify().ok());
  // The bricks file of the step (docs/store_format.md: a step directory holds `bricks`).
  const std::string bricks = JoinPath(JoinPath("s", (*store)->Info()->steps[0].entry.directory), "bricks");
  std::string bytes = *ReadFileToString(fs_.get(), bricks);
  bytes[bytes.size() / 2] ^= 0x40;
  auto file = fs_->NewWritableFile(bricks);
  ASSERT_TRUE(file.ok());
  ASSERT_TRUE((*file)->Append(bytes.data(), bytes.size()).ok());
  ASSERT_TRUE((*file)->Close().ok());
  const Status s = (*store)->Verify(0);
  EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.message();
  EXPECT_NE(s.message().find(bricks), std::string::npos) << s.message();
}

// Cancels after `after` units of work.
class CancellingProgress final : public Progress {
 public:
  explicit CancellingProgress(uint64_t after) : after_(after) {}
  void Start(uint64_t) override {}
  void Advance(uint64_t done) override { done_ += done; }
  bool Cancelled() const override { return done_ >= after_; }

 private:
  uint64_t after_;
  std::atomic<uint64_t> done_{0};
};

TEST_F(StoreTest, ACancelledIngestReturnsCancelledAndLeavesThePublishedStepsAsTheyWere) {
  auto store = Store::Create("s", fs_.get());
  MemoryVolumeSource first = MakeVolume(dims_, 0), second = MakeVolume(dims_, 1.0);
  ASSERT_TRUE((*store)->Ingest(0, &first, IngestOptions{}).ok());
  const uint64_t before = WalkBytes(fs_.get(), "s");
  for (uint64_t after : {uint64_t{0}, uint64_t{1}}) {
    CancellingProgress cancel(after);
    const Status s = (*store)->Ingest(0, &second, IngestOptions{}, &cancel).status();
    EXPECT_EQ(s.code(), Status::Code::kCancelled) << s.message();
  }
  EXPECT_EQ(*(*store)->Timesteps(), std::vector<int64_t>{0});
  EXPECT_EQ(WalkBytes(fs_.get(), "s"), before);
  EXPECT_TRUE(ReadAll(**(*store)->OpenStep(0)) == first.bytes());
}

TEST(StoreOnDiskTest, AStepOpenedBeforeAReplaceKeepsTheDataItOpened) {
  testing::ScratchDir dir;
  auto store = Store::Create(dir.File("s"));
  ASSERT_TRUE(store.ok());
  const Dims dims{33, 30, 27};
  MemoryVolumeSource old_data = MakeVolume(dims, 0), new_data = MakeVolume(dims, 2.0);
  ASSERT_TRUE((*store)->Ingest(0, &old_data, IngestOptions{}).ok());
  auto before = (*store)->OpenStep(0);
  ASSERT_TRUE(before.ok());
  ASSERT_TRUE(ReadAll(**before) == old_data.bytes());  // opens its files
  ASSERT_TRUE((*store)->Ingest(0, &new_data, IngestOptions{}).ok());
  EXPECT_TRUE(ReadAll(**before) == old_data.bytes());
  EXPECT_TRUE(ReadAll(**(*store)->OpenStep(0)) == new_data.bytes());
}

}  // namespace
}  // namespace voxstore
