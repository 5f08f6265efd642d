// A failed or killed ingest leaves every published step intact: for every N, failing the Nth write
// of a publish sequence (and then losing all unsynced data, as in a crash) keeps each step that
// was published before the failure present, byte-identical and readable.
#include <gtest/gtest.h>

#include <map>

#include "storage/store/blob_file.h"
#include "storage/store/brick_file_reader.h"
#include "storage/store/brick_file_writer.h"
#include "storage/store/catalog.h"
#include "storage/testing_file_system.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

constexpr uint32_t kRecordBytes = 100;

StoreDescription Description() {
  StoreDescription d;
  d.volume.dims = {33, 33, 17};
  d.volume.type = ScalarType::kUint8;
  d.compression = Compression::kZstd;
  return d;
}

// Writes a step (a brick file and an index blob, contents depending on `seed`) and publishes it.
Status WriteStep(FileSystem* fs, Catalog* catalog, int64_t t, int seed) {
  VOXSTORE_ASSIGN_OR_RETURN(StepWriter step, catalog->BeginStep(t));
  std::string records(300 * kRecordBytes, '\0');
  for (size_t i = 0; i < records.size(); ++i) records[i] = static_cast<char>((i * 7 + seed) % 251);
  BrickFileOptions options;
  options.records_per_chunk = 40;
  options.compression = seed % 2 ? Compression::kZstd : Compression::kNone;
  VOXSTORE_ASSIGN_OR_RETURN(auto writer, BrickFileWriter::Create(fs, JoinPath(step.path, "bricks"), kRecordBytes, options));
  for (int part = 0; part < 3; ++part) {
    VOXSTORE_RETURN_IF_ERROR(writer->Append(records.data() + part * 100 * kRecordBytes, 100));
  }
  VOXSTORE_ASSIGN_OR_RETURN(BrickFileSummary summary, writer->Finish());
  VOXSTORE_RETURN_IF_ERROR(WriteBlobFile(fs, JoinPath(step.path, "index"), "citree", "tree " + std::to_string(seed)));
  TimeStepEntry entry;
  entry.timestep = t;
  entry.directory = step.directory;
  entry.stats.metacells = summary.records;
  entry.stats.data_bytes = summary.file_bytes;
  return catalog->PublishStep(entry, &step);
}

// Every file of every published step, by path.
using Snapshot = std::map<std::string, std::string>;

Snapshot TakeSnapshot(FileSystem* fs, const Catalog& catalog) {
  Snapshot out;
  for (const TimeStepEntry& e : catalog.entries()) {
    for (const char* name : {"bricks", "index"}) {
      const std::string path = JoinPath(catalog.StepPath(e), name);
      auto bytes = ReadFileToString(fs, path);
      EXPECT_TRUE(bytes.ok()) << bytes.status().message();
      out[path] = bytes.ok() ? *bytes : "";
    }
  }
  return out;
}

// The store holds exactly `published`: same steps, same bytes, every file verifies.
void ExpectStoreHolds(FileSystem* fs, const std::string& dir, const std::vector<TimeStepEntry>& published,
                      const Snapshot& files) {
  auto catalog = Catalog::Open(fs, dir);
  ASSERT_TRUE(catalog.ok()) << catalog.status().message();
  EXPECT_EQ(catalog->entries(), published);
  EXPECT_EQ(TakeSnapshot(fs, *catalog), files);
  for (const TimeStepEntry& e : catalog->entries()) {
    auto reader = BrickFileReader::Open(fs, JoinPath(catalog->StepPath(e), "bricks"));
    ASSERT_TRUE(reader.ok()) << reader.status().message();
    EXPECT_TRUE((*reader)->VerifyAll().ok());
    EXPECT_TRUE(ReadBlobFile(fs, JoinPath(catalog->StepPath(e), "index"), "citree").ok());
  }
}

// Create, publish steps 0 and 1, replace step 0, publish step 2. Stops at the first failure;
// records what was published and its bytes after each successful publish.
struct SequenceResult {
  bool created = false;
  bool completed = false;
  std::vector<TimeStepEntry> published;
  Snapshot files;
};

SequenceResult RunSequence(FileSystem* fs, const std::string& dir) {
  SequenceResult result;
  auto catalog = Catalog::Create(fs, dir, Description());
  if (!catalog.ok()) return result;
  result.created = true;
  const std::pair<int64_t, int> steps[] = {{0, 1}, {1, 2}, {0, 3}, {2, 4}};
  for (const auto& [t, seed] : steps) {
    if (!WriteStep(fs, &*catalog, t, seed).ok()) return result;
    result.published = catalog->entries();
    result.files = TakeSnapshot(fs, *catalog);
  }
  result.completed = true;
  return result;
}

TEST(CatalogCrashTest, FailingTheNthWriteKeepsEveryPublishedStep) {
  uint64_t n = 1;
  for (;; ++n) {
    SCOPED_TRACE("failing write " + std::to_string(n));
    auto base = NewMemoryFileSystem();
    FaultInjectingFileSystem fs(base.get());
    fs.FailNthWrite(n);
    const SequenceResult result = RunSequence(&fs, "/store");
    ASSERT_TRUE(fs.DropUnsyncedData().ok());  // and the process dies
    if (result.completed) break;
    if (!result.created) {
      EXPECT_FALSE(Catalog::Open(base.get(), "/store").ok());
      continue;
    }
    ExpectStoreHolds(base.get(), "/store", result.published, result.files);
    // A later ingest into the damaged store works and cleans up.
    auto catalog = Catalog::Open(base.get(), "/store");
    ASSERT_TRUE(catalog.ok());
    ASSERT_TRUE(WriteStep(base.get(), &*catalog, 9, 9).ok());
    auto names = base->ListDir("/store");
    ASSERT_TRUE(names.ok());
    EXPECT_EQ(names->size(), catalog->entries().size() + 2);  // published step dirs, catalog.json, catalog.lock
  }
  EXPECT_GT(n, 20u);  // the sequence has that many appends; each was failed once
}

TEST(CatalogCrashTest, FailedRenameOfTheCatalogKeepsThePreviousOne) {
  auto base = NewMemoryFileSystem();
  FaultInjectingFileSystem fs(base.get());
  auto catalog = Catalog::Create(&fs, "/store", Description());
  ASSERT_TRUE(catalog.ok());
  ASSERT_TRUE(WriteStep(&fs, &*catalog, 0, 1).ok());
  const auto published = catalog->entries();
  const Snapshot files = TakeSnapshot(&fs, *catalog);
  fs.FailRenames(true);
  EXPECT_FALSE(WriteStep(&fs, &*catalog, 0, 2).ok());  // a replacement that cannot be published
  EXPECT_FALSE(WriteStep(&fs, &*catalog, 1, 3).ok());
  EXPECT_EQ(catalog->entries(), published);
  ExpectStoreHolds(base.get(), "/store", published, files);
  fs.FailRenames(false);
  auto reopened = Catalog::Open(&fs, "/store");
  ASSERT_TRUE(reopened.ok());
  ASSERT_TRUE(WriteStep(&fs, &*reopened, 1, 4).ok());
  auto names = base->ListDir("/store");
  ASSERT_TRUE(names.ok());  // the two failed attempts removed their directories
  EXPECT_EQ(*names,
            (std::vector<std::string>{"catalog.json", "catalog.lock", "t000000-000001", "t000001-000001"}));
}

TEST(CatalogCrashTest, CrashAfterPublishKeepsTheStepOnDisk) {
  testing::ScratchDir scratch;
  const std::string dir = scratch.File("store");
  FaultInjectingFileSystem fs(DefaultFileSystem());
  auto catalog = Catalog::Create(&fs, dir, Description());
  ASSERT_TRUE(catalog.ok());
  ASSERT_TRUE(WriteStep(&fs, &*catalog, 0, 1).ok());
  ASSERT_TRUE(WriteStep(&fs, &*catalog, 1, 2).ok());
  const auto published = catalog->entries();
  const Snapshot files = TakeSnapshot(&fs, *catalog);
  {  // killed while writing the next step: its brick file never reaches Finish()
    auto step = catalog->BeginStep(2);
    ASSERT_TRUE(step.ok());
    auto writer = BrickFileWriter::Create(&fs, JoinPath(step->path, "bricks"), kRecordBytes);
    ASSERT_TRUE(writer.ok());
    const std::string records(5000 * kRecordBytes, 'x');
    ASSERT_TRUE((*writer)->Append(records.data(), 5000).ok());
  }
  ASSERT_TRUE(fs.DropUnsyncedData().ok());
  ExpectStoreHolds(DefaultFileSystem(), dir, published, files);
}

}  // namespace
}  // namespace voxstore
