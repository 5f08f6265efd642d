// Several writers of one store (storage/store/catalog.h, "Several processes may write one store"):
// each Catalog object below is opened before the others publish, as two ingest processes would be.
// Parallel steps all land, two writers of one step get distinct directories and one consistent
// result, a live writer's directory survives other writers' cleanups, and a dead writer's goes.
#include <gtest/gtest.h>

#include <optional>
#include <thread>

#include "storage/store/blob_file.h"
#include "storage/store/catalog.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

StoreDescription Description() {
  StoreDescription d;
  d.volume.dims = {33, 17, 9};
  d.volume.type = ScalarType::kUint16;
  return d;
}

TimeStepEntry EntryOf(const StepWriter& step, uint64_t metacells) {
  TimeStepEntry e;
  e.timestep = step.timestep;
  e.directory = step.directory;
  e.stats.metacells = metacells;
  return e;
}

Status WriteIndex(FileSystem* fs, const StepWriter& step, const std::string& text) {
  return WriteBlobFile(fs, JoinPath(step.path, "index"), "citree", text);
}

class CatalogWritersTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(Catalog::Create(fs_.get(), dir_, Description()).ok()); }
  Catalog OpenWriter() {
    auto c = Catalog::Open(fs_.get(), dir_);
    EXPECT_TRUE(c.ok()) << c.status().message();
    return std::move(*c);
  }
  std::vector<std::string> Names() { return fs_->ListDir(dir_).value(); }

  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  const std::string dir_ = "/store";
};

TEST_F(CatalogWritersTest, WritersOfDifferentStepsBothLand) {
  Catalog a = OpenWriter(), b = OpenWriter();
  auto step1 = a.BeginStep(1);
  auto step2 = b.BeginStep(2);
  ASSERT_TRUE(step1.ok() && step2.ok());
  ASSERT_TRUE(WriteIndex(fs_.get(), *step1, "one").ok());
  ASSERT_TRUE(WriteIndex(fs_.get(), *step2, "two").ok());
  ASSERT_TRUE(a.PublishStep(EntryOf(*step1, 1), &*step1).ok());
  ASSERT_TRUE(b.PublishStep(EntryOf(*step2, 2), &*step2).ok());  // b never saw step 1 before
  EXPECT_EQ(b.timesteps(), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(OpenWriter().timesteps(), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(Names(), (std::vector<std::string>{"catalog.json", "catalog.lock", "t000001-000001", "t000002-000001"}));
  for (const char* d : {"t000001-000001", "t000002-000001"}) {  // published directories hold no lock file
    EXPECT_FALSE(fs_->FileExists(JoinPath(JoinPath(dir_, d), kWriterLockFileName))) << d;
  }
}

TEST_F(CatalogWritersTest, WritersOfOneStepGetDistinctDirectoriesAndTheLastPublishWins) {
  Catalog a = OpenWriter(), b = OpenWriter();
  auto first = a.BeginStep(3);
  auto second = b.BeginStep(3);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_NE(first->directory, second->directory);
  ASSERT_TRUE(WriteIndex(fs_.get(), *first, "a").ok());
  ASSERT_TRUE(WriteIndex(fs_.get(), *second, "b").ok());
  ASSERT_TRUE(b.PublishStep(EntryOf(*second, 2), &*second).ok());
  ASSERT_TRUE(a.PublishStep(EntryOf(*first, 1), &*first).ok());
  Catalog now = OpenWriter();
  ASSERT_EQ(now.entries(), (std::vector<TimeStepEntry>{EntryOf(*first, 1)}));
  EXPECT_EQ(ReadBlobFile(fs_.get(), JoinPath(now.StepPath(now.entries()[0]), "index"), "citree").value(), "a");
  EXPECT_EQ(Names(), (std::vector<std::string>{"catalog.json", "catalog.lock", first->directory}));
}

TEST_F(CatalogWritersTest, ALiveWritersDirectorySurvivesAnotherWritersCleanup) {
  Catalog a = OpenWriter(), b = OpenWriter();
  auto in_progress = a.BeginStep(5);
  ASSERT_TRUE(in_progress.ok());
  ASSERT_TRUE(WriteIndex(fs_.get(), *in_progress, "five").ok());
  auto other = b.BeginStep(6);  // BeginStep and PublishStep both clean up
  ASSERT_TRUE(other.ok());
  ASSERT_TRUE(b.PublishStep(EntryOf(*other, 6), &*other).ok());
  ASSERT_TRUE(fs_->IsDirectory(in_progress->path));
  EXPECT_TRUE(fs_->FileExists(JoinPath(in_progress->path, "index")));
  ASSERT_TRUE(a.PublishStep(EntryOf(*in_progress, 5), &*in_progress).ok());
  EXPECT_EQ(OpenWriter().timesteps(), (std::vector<int64_t>{5, 6}));
}

TEST_F(CatalogWritersTest, ADeadWritersDirectoryIsRemovedByTheNextWriter) {
  // A killed ingest's directory: files, and a writer.lock nobody holds (or none at all).
  for (const char* name : {"t000007-000001", "t000008-000004"}) {
    const std::string d = JoinPath(dir_, name);
    ASSERT_TRUE(fs_->CreateDirs(d).ok());
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), JoinPath(d, "bricks"), "partial").ok());
  }
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), JoinPath(dir_, "t000007-000001/writer.lock"), "").ok());
  Catalog a = OpenWriter();
  auto step = a.BeginStep(7);
  ASSERT_TRUE(step.ok());
  EXPECT_EQ(step->directory, "t000007-000002");  // a fresh generation
  EXPECT_EQ(Names(), (std::vector<std::string>{"catalog.json", "catalog.lock", "t000007-000002"}));
}

TEST_F(CatalogWritersTest, AStepWriterDestroyedUnpublishedRemovesItsDirectory) {
  Catalog a = OpenWriter();
  std::string path;
  {
    auto step = a.BeginStep(4);
    ASSERT_TRUE(step.ok());
    path = step->path;
    ASSERT_TRUE(WriteIndex(fs_.get(), *step, "four").ok());
    ASSERT_TRUE(fs_->CreateDirs(JoinPath(path, "scratch")).ok());
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), JoinPath(path, "scratch/bucket-0.tmp"), "x").ok());
  }  // a failed or cancelled ingest returns here
  EXPECT_FALSE(fs_->IsDirectory(path));
  EXPECT_EQ(Names(), (std::vector<std::string>{"catalog.json", "catalog.lock"}));
  EXPECT_TRUE(OpenWriter().timesteps().empty());
}

TEST_F(CatalogWritersTest, PublishWaitsForTheStoreLockAndKeepsWhatTheHolderPublished) {
  Catalog a = OpenWriter(), b = OpenWriter();
  auto mine = a.BeginStep(1);
  auto theirs = b.BeginStep(2);
  ASSERT_TRUE(mine.ok() && theirs.ok());
  auto held = std::make_optional(a.LockStore());
  ASSERT_TRUE(held->ok());
  auto probe = fs_->TryLockFile(JoinPath(dir_, kStoreLockFileName));
  ASSERT_TRUE(probe.ok());
  EXPECT_EQ(*probe, nullptr) << "the store lock is not exclusive";
  Status published = Status::Cancelled("not run");
  std::thread publisher([&] { published = b.PublishStep(EntryOf(*theirs, 2), &*theirs); });  // waits
  ASSERT_TRUE(a.PublishStep(EntryOf(*mine, 1), &*mine, &**held).ok());  // under the lock it holds
  held.reset();
  publisher.join();
  ASSERT_TRUE(published.ok()) << published.message();
  EXPECT_EQ(OpenWriter().timesteps(), (std::vector<int64_t>{1, 2}));
  Catalog other = Catalog::Create(fs_.get(), "/other", Description()).value();
  auto wrong = other.LockStore();
  ASSERT_TRUE(wrong.ok());
  auto step = a.BeginStep(3);
  ASSERT_TRUE(step.ok());
  EXPECT_EQ(a.PublishStep(EntryOf(*step, 3), &*step, &*wrong).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace voxstore
