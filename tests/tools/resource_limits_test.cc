// Real `voxstore` processes short of a resource (issue 18): a memory budget below one unit of work,
// few file descriptors, a read-only store, a full disk. Each either answers exactly as with plenty,
// or fails with a one-line message and a non-zero exit; never a signal or a sanitizer report. The
// read-only and full-disk tests mount a file system (root and mount(8) needed; they skip otherwise).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tests/support/test_support.h"

namespace voxstore {
namespace {

// One line of text and the exit status of a process that failed cleanly.
void ExpectOneLineFailure(int rc, const std::string& out, const std::string& what) {
  EXPECT_GT(rc, 0) << what << ": " << out;
  EXPECT_LT(rc, 128) << what << " died of a signal: " << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << what << ": " << out;
  EXPECT_EQ(out.find("Sanitizer"), std::string::npos) << what << ": " << out;
}

std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    names.push_back(std::filesystem::relative(e.path(), dir));
  }
  std::sort(names.begin(), names.end());
  return names;
}

// A file system mounted on a fresh directory for the test's lifetime.
class Mount {
 public:
  // `options` follow mount(8), e.g. "-t tmpfs -o size=2m tmpfs".
  Mount(const std::string& options, const std::string& dir) : dir_(dir) {
    std::filesystem::create_directories(dir);
    mounted_ = testing::RunCommand("mount " + options + " " + dir, &error_) == 0;
  }
  ~Mount() {
    std::string out;
    if (mounted_) testing::RunCommand("umount " + dir_, &out);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string dir_, error_;
  bool mounted_ = false;
};

class ResourceLimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(Run("synth --kind noise --dims 40,36,34 --out " + dir_.File("v.raw")), 0) << out_;
    ASSERT_EQ(Run("ingest --input " + dir_.File("v.nhdr") + " --store " + store_), 0) << out_;
    ASSERT_EQ(Run(Query(store_)), 0) << out_;
    query_ref_ = out_;
    ASSERT_EQ(Run(Render(store_, dir_.File("ref.png"))), 0) << out_;
  }
  // Runs the binary with `args` through sh, after `limits` (shell commands such as ulimit).
  int Run(const std::string& args, const std::string& limits = "") {
    return testing::RunCommand("sh -c '" + limits + " exec " + bin_ + " " + args + "'", &out_);
  }
  static std::string Query(const std::string& store) {
    return "query --store " + store + " --iso 127.5 --count-only";
  }
  static std::string Render(const std::string& store, const std::string& out) {
    return "render --store " + store + " --timestep 0 --iso 127.5 --view far --size 32x24 --out " + out;
  }
  bool SameImage(const std::string& png) const {
    std::string out;
    return testing::RunCommand("cmp " + png + " " + dir_.File("ref.png"), &out) == 0;
  }

  testing::ScratchDir dir_;
  const std::string bin_ = testing::VoxstoreBinary();
  const std::string store_ = dir_.File("store");
  std::string out_, query_ref_;
};

// The query needs its read buffers whole and says so; the block cache keeps only the blocks in use
// when its budget is below one block, so the render still gives the same image.
TEST_F(ResourceLimitsTest, AMemoryBudgetBelowOneUnitOfWork) {
  ExpectOneLineFailure(Run(Query(store_) + " --memory-budget 1M"), out_, "query --memory-budget 1M");
  const std::string png = dir_.File("budget.png");
  ASSERT_EQ(Run(Render(store_, png) + " --cache-budget 1K"), 0) << out_;
  EXPECT_TRUE(SameImage(png));
}

TEST_F(ResourceLimitsTest, FewFileDescriptorsGiveTheAnswerOrOneLine) {
  for (int n : {32, 4}) {  // 4: stdin, stdout, stderr and one more
    SCOPED_TRACE("ulimit -n " + std::to_string(n));
    const std::string limit = "ulimit -n " + std::to_string(n) + ";";
    if (const int rc = Run(Query(store_), limit); rc == 0) {
      EXPECT_EQ(out_, query_ref_);
    } else {
      ExpectOneLineFailure(rc, out_, "query");
    }
    const std::string png = dir_.File("fd.png");
    if (const int rc = Run(Render(store_, png), limit); rc == 0) {
      EXPECT_TRUE(SameImage(png));
    } else {
      ExpectOneLineFailure(rc, out_, "render");
    }
  }
}

TEST_F(ResourceLimitsTest, AReadOnlyStoreIsReadAndRefusesIngestInOneLine) {
  const std::string ro = dir_.File("ro");
  Mount bind("--bind " + store_, ro);
  if (!bind.mounted()) GTEST_SKIP() << "cannot bind-mount (needs root and mount(8)): " << bind.error();
  std::string out;
  ASSERT_EQ(testing::RunCommand("mount -o remount,bind,ro " + ro, &out), 0) << out;
  const std::vector<std::string> before = Listing(store_);
  ASSERT_EQ(Run(Query(ro)), 0) << out_;
  EXPECT_EQ(out_, query_ref_);
  const std::string png = dir_.File("ro.png");
  ASSERT_EQ(Run(Render(ro, png)), 0) << out_;
  EXPECT_TRUE(SameImage(png));
  EXPECT_EQ(Run("info --verify --store " + ro), 0) << out_;
  ExpectOneLineFailure(Run("ingest --input " + dir_.File("v.nhdr") + " --store " + ro + " --timestep 1"),
                       out_, "ingest");
  EXPECT_EQ(Listing(store_), before);
}

TEST_F(ResourceLimitsTest, AnIngestOutOfSpaceFailsInOneLineAndLeavesNothingBehind) {
  const std::string disk = dir_.File("disk");
  Mount tmpfs("-t tmpfs -o size=2m tmpfs", disk);
  if (!tmpfs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs (needs root and mount(8)): " << tmpfs.error();
  const std::string store = disk + "/store";
  ASSERT_EQ(Run("ingest --input " + dir_.File("v.nhdr") + " --store " + store), 0) << out_;
  ASSERT_EQ(Run(Query(store)), 0) << out_;
  ASSERT_EQ(out_, query_ref_);
  // Fill the disk but 48 KiB, less than the ~110 KB a step takes: neither a new step nor a
  // replacement of step 0 fits, and both run out in the middle of writing.
  const auto free_bytes = std::filesystem::space(disk).available;
  ASSERT_GT(free_bytes, 48u << 10);
  std::ofstream(disk + "/filler", std::ios::binary) << std::string(free_bytes - (48u << 10), '\0');
  const std::vector<std::string> published = Listing(store);
  for (int t : {1, 0}) {
    SCOPED_TRACE("ingest of step " + std::to_string(t));
    const int rc = Run("ingest --input " + dir_.File("v.nhdr") + " --store " + store + " --timestep " +
                       std::to_string(t));
    ExpectOneLineFailure(rc, out_, "ingest");
    EXPECT_NE(out_.find("No space left on device"), std::string::npos) << out_;
    EXPECT_EQ(Listing(store), published) << "the failed ingest left files behind";
    ASSERT_EQ(Run(Query(store)), 0) << out_;
    EXPECT_EQ(out_, query_ref_);
    EXPECT_EQ(Run("info --verify --store " + store), 0) << out_;
  }
}

}  // namespace
}  // namespace voxstore
