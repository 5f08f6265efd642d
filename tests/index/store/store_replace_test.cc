// A reader of a step that a writer replaces sees the old or the new data, never an error
// (voxstore/store.h, "Durability"), whichever of its files it opens after the replace: the
// windows are hit every time, on the in-memory file system, by a writer that replaces the step at
// a chosen point of the reader's open (a hook), or between OpenStep and the reader's first read.
// The reference is the input volume itself. Plain and partitioned stores.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "index/store/store_step.h"
#include "storage/store/reader_pin.h"
#include "storage/testing_file_system.h"
#include "tests/support/memory_volume_source.h"
#include "voxstore/store.h"

namespace voxstore {
namespace {

using testing::MemoryVolumeSource;

MemoryVolumeSource MakeVolume(Dims dims, double phase) {
  VolumeInfo info{dims, ScalarType::kUint16};
  std::vector<char> bytes(info.TotalBytes());
  auto* v = reinterpret_cast<uint16_t*>(bytes.data());
  for (int64_t z = 0; z < dims.z; ++z)
    for (int64_t y = 0; y < dims.y; ++y)
      for (int64_t x = 0; x < dims.x; ++x) {
        *v++ = static_cast<uint16_t>(2000 + 1500 * std::sin(x * 0.21 + phase) * std::cos(y * 0.17 + z * 0.13));
      }
  return MemoryVolumeSource(info, std::move(bytes));
}

// Runs `hook` once, just before the first CreateDirs of a path ending in `suffix` after Arm().
class HookFileSystem final : public ForwardingFileSystem {
 public:
  using ForwardingFileSystem::ForwardingFileSystem;
  void Arm(std::string suffix, std::function<void()> hook) {
    suffix_ = std::move(suffix);
    hook_ = std::move(hook);
  }
  bool fired() const { return fired_; }
  Status CreateDirs(const std::string& path) override {
    if (hook_ && path.size() >= suffix_.size() && path.compare(path.size() - suffix_.size(), suffix_.size(), suffix_) == 0) {
      auto hook = std::move(hook_);
      hook_ = nullptr;
      hook();
      fired_ = true;
    }
    return ForwardingFileSystem::CreateDirs(path);
  }

 private:
  std::string suffix_;
  std::function<void()> hook_;
  bool fired_ = false;
};

// Names of the step directories of time step 0 in `dir`.
std::vector<std::string> GenerationsOfStep0(FileSystem* fs, const std::string& dir) {
  std::vector<std::string> out;
  for (const std::string& name : *fs->ListDir(dir)) {
    if (name.rfind("t000000-", 0) == 0) out.push_back(name);
  }
  return out;
}

// The directories holding step directories: the store and, when partitioned, its partitions.
std::vector<std::string> StepParents(int partitions) {
  if (partitions == 1) return {"s"};
  std::vector<std::string> dirs{"s"};
  for (int r = 0; r < partitions; ++r) dirs.push_back("s/part-00" + std::to_string(r));
  return dirs;
}

std::vector<char> ReadAll(const Step& step) {
  const Dims& d = step.info().dims;
  auto box = step.ReadBox(VoxelBox{{0, 0, 0}, {d.x, d.y, d.z}});
  EXPECT_TRUE(box.ok()) << box.status().message();
  if (!box.ok()) return {};
  std::vector<char> out(static_cast<size_t>(step.info().TotalBytes()));
  EXPECT_TRUE((*box)->ReadSlices(0, d.z, out.data()).ok());
  return out;
}

class StoreReplaceTest : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    options_.partitions = GetParam();
    store_ = std::move(*Store::Create("s", &fs_));
    ASSERT_TRUE(store_->Ingest(0, &old_, options_).ok());
  }
  void Replace() { ASSERT_TRUE(store_->Ingest(0, &new_, options_).ok()); }

  std::unique_ptr<FileSystem> memory_ = NewMemoryFileSystem();
  HookFileSystem fs_{memory_.get()};
  const Dims dims_{29, 26, 23};
  MemoryVolumeSource old_ = MakeVolume(dims_, 0), new_ = MakeVolume(dims_, 2.0);
  IngestOptions options_;
  std::unique_ptr<Store> store_;
};

TEST_P(StoreReplaceTest, FilesOpenedLazilyAfterAReplaceAreThoseOfTheGenerationOpened) {
  auto step = store_->OpenStep(0);  // reads the catalogs; opens no data file yet
  ASSERT_TRUE(step.ok()) << step.status().message();
  Replace();
  const index::StoreStep& opened = index::AsStoreStep(**step);
  for (int r = 0; r < GetParam(); ++r) {
    auto part = opened.Partition(r);  // a rank's tree and bricks
    ASSERT_TRUE(part.ok()) << part.status().message();
  }
  EXPECT_TRUE(ReadAll(**step) == old_.bytes());  // the metacells of every partition
  EXPECT_TRUE(ReadAll(**store_->OpenStep(0)) == new_.bytes());
  EXPECT_TRUE(store_->Verify().ok());
  for (const std::string& dir : StepParents(GetParam())) {
    EXPECT_EQ(GenerationsOfStep0(&fs_, dir).size(), 2u) << dir << ": the pinned generation stays";
  }

  // Once the reader is gone, the next writer removes the replaced generation and the pins.
  step->reset();
  MemoryVolumeSource other = MakeVolume(dims_, 1.0);
  ASSERT_TRUE(store_->Ingest(1, &other, options_).ok());
  for (const std::string& dir : StepParents(GetParam())) {
    EXPECT_EQ(GenerationsOfStep0(&fs_, dir).size(), 1u) << dir;
    EXPECT_TRUE(fs_.ListDir(JoinPath(dir, kReaderPinDirName))->empty()) << dir;
  }
}

TEST_P(StoreReplaceTest, AReplacePublishedBetweenTheCatalogReadAndThePinGivesTheNewData) {
  fs_.Arm("/readers", [&] { Replace(); });
  auto step = store_->OpenStep(0);
  ASSERT_TRUE(fs_.fired());
  ASSERT_TRUE(step.ok()) << step.status().message();
  EXPECT_TRUE(ReadAll(**step) == new_.bytes());
}

TEST_P(StoreReplaceTest, InfoAndVerifyDuringAReplaceDescribeAWholeGeneration) {
  MemoryVolumeSource third = MakeVolume(dims_, 3.0);
  fs_.Arm("/readers", [&] { Replace(); });
  auto info = store_->Info();
  ASSERT_TRUE(fs_.fired());
  ASSERT_TRUE(info.ok()) << info.status().message();
  ASSERT_EQ(info->steps.size(), 1u);
  EXPECT_EQ(info->steps[0].entry, store_->Info()->steps[0].entry);  // the new generation's
  fs_.Arm("/readers", [&] { ASSERT_TRUE(store_->Ingest(0, &third, options_).ok()); });
  EXPECT_TRUE(store_->Verify().ok());
  EXPECT_TRUE(fs_.fired());
}

TEST_P(StoreReplaceTest, APinLeftByADeadReaderDoesNotKeepAGeneration) {
  const std::string first = GenerationsOfStep0(&fs_, "s").front();
  ASSERT_TRUE(fs_.CreateDirs("s/readers").ok());
  ASSERT_TRUE(fs_.NewWritableFile("s/readers/" + first + ".999999-0").ok());  // no lock: its process is gone
  Replace();
  EXPECT_EQ(GenerationsOfStep0(&fs_, "s").size(), 1u);
  EXPECT_TRUE(fs_.ListDir("s/readers")->empty());
}

INSTANTIATE_TEST_SUITE_P(Partitions, StoreReplaceTest, ::testing::Values(1, 3));

}  // namespace
}  // namespace voxstore
