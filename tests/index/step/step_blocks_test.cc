#include "index/step/step_blocks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "index/step/partitioned_ingest.h"
#include "index/step/time_step_ingest.h"
#include "index/step/time_step_reader.h"
#include "storage/testing_file_system.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::index {
namespace {

using testing::MemoryVolumeSource;

// A uint16 blob over a constant background (so some metacells are not stored), shifted by `phase`.
MemoryVolumeSource Blob(Dims dims, double phase) {
  std::vector<uint16_t> v;
  for (int64_t z = 0; z < dims.z; ++z)
    for (int64_t y = 0; y < dims.y; ++y)
      for (int64_t x = 0; x < dims.x; ++x) {
        const double r = std::hypot(x - 0.4 * dims.x - phase, y - 0.5 * dims.y, z - 0.6 * dims.z);
        v.push_back(static_cast<uint16_t>(r > 12 ? 100 : 100 + 900 * std::cos(r * 0.13)));
      }
  return MemoryVolumeSource::FromSamples(VolumeInfo{dims, ScalarType::kUint16}, v);
}

std::string StepDir(FileSystem* fs, const std::string& store, int64_t t) {
  auto catalog = Catalog::Open(fs, store);
  EXPECT_TRUE(catalog.ok());
  return catalog->StepPath(*catalog->Find(t));
}

std::string FileText(FileSystem* fs, const std::string& path) {
  auto text = ReadFileToString(fs, path);
  return text.ok() ? *text : "missing";
}

// Every file of a step directory, by name.
std::vector<std::pair<std::string, std::string>> StepFiles(FileSystem* fs, const std::string& store,
                                                           int64_t t) {
  const std::string dir = StepDir(fs, store, t);
  std::vector<std::pair<std::string, std::string>> files;
  auto names = fs->ListDir(dir);
  EXPECT_TRUE(names.ok());
  for (const std::string& name : *names) files.emplace_back(name, FileText(fs, JoinPath(dir, name)));
  return files;
}

TimeStepEntry Entry(FileSystem* fs, const std::string& store, int64_t t) {
  return *Catalog::Open(fs, store)->Find(t);
}

IngestOptions NoBlocks(Compression compression = Compression::kNone) {
  IngestOptions options;
  options.blocks = false;
  options.compression = compression;
  return options;
}

TEST(StepBlocksTest, BlocksAddedLaterAreTheFilesAnIngestWrites) {
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    auto fs = NewMemoryFileSystem();
    MemoryVolumeSource source = Blob({37, 29, 43}, 0);
    IngestOptions with_blocks;
    with_blocks.compression = compression;
    ASSERT_TRUE(IngestTimeStep(fs.get(), "/with", 3, &source, with_blocks, nullptr).ok());
    ASSERT_TRUE(IngestTimeStep(fs.get(), "/later", 3, &source, NoBlocks(compression), nullptr).ok());
    const auto bricks_and_index = StepFiles(fs.get(), "/later", 3);
    ASSERT_EQ(bricks_and_index.size(), 2u);

    auto added = AddStepBlocks(fs.get(), "/later", 3, &source, 2, nullptr);
    ASSERT_TRUE(added.ok()) << added.status().message();
    EXPECT_TRUE(added->added);
    EXPECT_EQ(StepFiles(fs.get(), "/later", 3), StepFiles(fs.get(), "/with", 3));
    // The catalog entry gains the same figures; the directory is the same.
    TimeStepEntry expected = Entry(fs.get(), "/with", 3);
    expected.directory = Entry(fs.get(), "/later", 3).directory;
    EXPECT_EQ(Entry(fs.get(), "/later", 3), expected);
    EXPECT_EQ(added->entry, expected);
    auto catalog = Catalog::Open(fs.get(), "/later");
    ASSERT_TRUE(catalog.ok());
    auto step = OpenTimeStep(fs.get(), *catalog, 3);
    ASSERT_TRUE(step.ok()) << step.status().message();
    EXPECT_TRUE(step->bricks->VerifyAll().ok());

    // Idempotent: a second run finds the files and changes nothing.
    const uint64_t before = source.slices_read();
    auto again = AddStepBlocks(fs.get(), "/later", 3, &source, 2, nullptr);
    ASSERT_TRUE(again.ok()) << again.status().message();
    EXPECT_FALSE(again->added);
    EXPECT_EQ(source.slices_read(), before);
    EXPECT_EQ(StepFiles(fs.get(), "/later", 3), StepFiles(fs.get(), "/with", 3));
  }
}

TEST(StepBlocksTest, OneLineErrors) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = Blob({24, 24, 24}, 0);
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/s", 0, &source, NoBlocks(), nullptr).ok());
  ASSERT_TRUE(
      IngestPartitionedTimeStep(fs.get(), "/p", 0, &source, NoBlocks(), PartitionOptions{2, {}}, nullptr)
          .ok());
  MemoryVolumeSource other_grid = Blob({24, 24, 32}, 0);
  MemoryVolumeSource other_data = Blob({24, 24, 24}, 3);
  struct Case {
    std::string store;
    int64_t timestep;
    VolumeSource* source;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {"/none", 0, &source, "/none: not a voxstore store"},
           {"/s", 5, &source, "store /s: no time step 5 (has 0)"},
           {"/p", 0, &source,
            "store /p is split into 2 partitions: --blocks adds block files to a step of a plain store"},
           {"/s", 0, &other_grid, "store /s: grid"},
           {"/s", 0, &other_data, "its metacells differ from time step 0 of store /s"}}) {
    auto r = AddStepBlocks(fs.get(), c.store, c.timestep, c.source, 1, nullptr);
    ASSERT_FALSE(r.ok()) << c.expected;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
    EXPECT_EQ(r.status().message().find('\n'), std::string::npos) << r.status().message();
  }
  EXPECT_EQ(StepFiles(fs.get(), "/s", 0).size(), 2u);  // bricks and index only
}

// Fails the renames, then the Nth write of the command for every N: the step keeps its bricks and
// index, stays queryable, shows no temporary or partial file, and a rerun completes it.
TEST(StepBlocksCrashTest, AFailedCommandLeavesTheStepAsItWas) {
  auto base = NewMemoryFileSystem();
  FaultInjectingFileSystem fs(base.get());
  MemoryVolumeSource source = Blob({21, 19, 26}, 1);
  ASSERT_TRUE(IngestTimeStep(&fs, "/with", 0, &source, {}, nullptr).ok());
  const auto complete = StepFiles(&fs, "/with", 0);
  ASSERT_TRUE(IngestTimeStep(&fs, "/s", 0, &source, NoBlocks(), nullptr).ok());
  const auto original = StepFiles(&fs, "/s", 0);
  const TimeStepEntry original_entry = Entry(&fs, "/s", 0);
  TimeStepEntry complete_entry = Entry(&fs, "/with", 0);
  complete_entry.directory = original_entry.directory;

  ASSERT_TRUE(IngestTimeStep(&fs, "/count", 0, &source, NoBlocks(), nullptr).ok());
  const uint64_t before = fs.appends();
  ASSERT_TRUE(AddStepBlocks(&fs, "/count", 0, &source, 1, nullptr).ok());
  const uint64_t writes = fs.appends() - before;
  ASSERT_GT(writes, 4u);
  for (uint64_t n = 0; n <= writes; ++n) {
    if (n == 0) {
      fs.FailRenames(true);
    } else {
      fs.FailNthWrite(n);
    }
    auto r = AddStepBlocks(&fs, "/s", 0, &source, 1, nullptr);
    fs.ClearFaults();
    ASSERT_FALSE(r.ok()) << "write " << n;
    // Each file is the step's own or a complete new one (a failed catalog write comes after the
    // renames); never a temporary or partial file.
    for (const auto& file : StepFiles(&fs, "/s", 0)) {
      const bool kept = std::find(original.begin(), original.end(), file) != original.end();
      const bool added = std::find(complete.begin(), complete.end(), file) != complete.end();
      EXPECT_TRUE(kept || added) << "write " << n << ": " << file.first << " after " << r.status().message();
    }
    for (const auto& file : original) {
      EXPECT_EQ(FileText(&fs, JoinPath(StepDir(&fs, "/s", 0), file.first)), file.second) << "write " << n;
    }
    EXPECT_EQ(Entry(&fs, "/s", 0), original_entry) << "write " << n;
    auto catalog = Catalog::Open(&fs, "/s");
    ASSERT_TRUE(catalog.ok());
    auto step = OpenTimeStep(&fs, *catalog, 0);
    ASSERT_TRUE(step.ok()) << step.status().message();
    EXPECT_TRUE(step->bricks->VerifyAll().ok());
  }
  auto rerun = AddStepBlocks(&fs, "/s", 0, &source, 1, nullptr);
  ASSERT_TRUE(rerun.ok()) << rerun.status().message();
  EXPECT_EQ(StepFiles(&fs, "/s", 0), complete);
  EXPECT_EQ(Entry(&fs, "/s", 0), complete_entry);
}

// A killed command leaves its scratch directory (with partial files) in the step: the step still
// opens, and the next run clears it and completes.
TEST(StepBlocksCrashTest, ARerunClearsWhatAKilledCommandLeft) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = Blob({21, 19, 26}, 2);
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/with", 0, &source, {}, nullptr).ok());
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/s", 0, &source, NoBlocks(), nullptr).ok());
  const std::string scratch = JoinPath(StepDir(fs.get(), "/s", 0), "new-blocks.tmp");
  ASSERT_TRUE(fs->CreateDirs(scratch).ok());
  ASSERT_TRUE(WriteFileAtomically(fs.get(), JoinPath(scratch, "blocks4.vxb"), "partial").ok());
  ASSERT_TRUE(WriteFileAtomically(fs.get(), JoinPath(scratch, "spatial8.vxs.tmp"), "partial").ok());
  auto catalog = Catalog::Open(fs.get(), "/s");
  ASSERT_TRUE(catalog.ok());
  ASSERT_TRUE(OpenTimeStep(fs.get(), *catalog, 0).ok());

  auto r = AddStepBlocks(fs.get(), "/s", 0, &source, 1, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(fs->IsDirectory(scratch));
  EXPECT_EQ(StepFiles(fs.get(), "/s", 0), StepFiles(fs.get(), "/with", 0));
}

}  // namespace
}  // namespace voxstore::index
