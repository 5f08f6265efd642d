// `voxstore ingest --blocks` end to end on an in-memory file system (tools/ingest_command.cc): a
// step ingested with --no-blocks gains its block files and then renders like a step ingested with them.
#include <gtest/gtest.h>

#include <sstream>

#include "render/image.h"
#include "tests/render/test_volumes.h"
#include "tools/command.h"

namespace voxstore {
namespace {

class IngestCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const auto& [name, dims] :
         {std::pair{kInput, Dims{40, 36, 32}}, std::pair{kOther, Dims{40, 36, 24}}}) {
      const auto values = testing::WavyField(dims);
      ASSERT_TRUE(WriteFileAtomically(fs_.get(), name, std::string(values.begin(), values.end())).ok());
    }
  }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  // Renders step 0 of `store` into `out` (EXR: colour and depth).
  int Render(const std::string& store, const std::string& block, const std::string& out) {
    return Run({"render", "--store", store, "--timestep", "0", "--iso", "131.5", "--view", "close", "--phi",
                "45", "--size", "48x40", "--block", block, "--out", out});
  }
  static constexpr char kInput[] = "v_40x36x32_uint8.raw";
  static constexpr char kOther[] = "w_40x36x24_uint8.raw";
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(IngestCommandTest, BlocksAddedLaterRenderLikeBlocksWrittenAtIngest) {
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "with"}), 0) << err_.str();
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "later", "--no-blocks"}), 0) << err_.str();
  EXPECT_NE(Render("later", "4", "none.exr"), 0);
  EXPECT_NE(err_.str().find("no block file"), std::string::npos) << err_.str();

  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "later", "--timestep", "0", "--blocks"}), 0)
      << err_.str();
  EXPECT_EQ(out_.str().rfind("added blocks of 4^3 and 8^3 cells to time step 0 of later: block files ", 0),
            0u)
      << out_.str();
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "later", "--blocks"}), 0) << err_.str();
  EXPECT_EQ(out_.str(), "time step 0 of later already has its block files\n");
  for (const std::string block : {"4", "8"}) {
    ASSERT_EQ(Render("with", block, "with.exr"), 0) << err_.str();
    ASSERT_EQ(Render("later", block, "later.exr"), 0) << err_.str();
    auto with = render::ReadExr(fs_.get(), "with.exr");
    auto later = render::ReadExr(fs_.get(), "later.exr");
    ASSERT_TRUE(with.ok() && later.ok());
    EXPECT_EQ(later->depth, with->depth) << block;
    EXPECT_EQ(later->rgba, with->rgba) << block;
  }
}

TEST_F(IngestCommandTest, BlocksRejectsBadArgumentsWithOneLine) {
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "s", "--no-blocks"}), 0) << err_.str();
  auto expect_error = [&](std::vector<std::string> args, const std::string& message) {
    args.insert(args.begin(), "ingest");
    EXPECT_NE(Run(args), 0);
    EXPECT_EQ(err_.str(), "voxstore ingest: " + message + "\n");
  };
  expect_error({"--input", kInput, "--store", "s", "--timestep", "2", "--blocks"},
               "store s: no time step 2 (has 0)");
  expect_error({"--input", kInput, "--store", "s", "--blocks", "--no-blocks"},
               "--blocks: adds block files to a published step; expected no --no-blocks or --partitions");
  expect_error({"--input", kInput, "--store", "none", "--blocks"},
               "none: not a voxstore store (no such directory)");
  EXPECT_NE(Run({"ingest", "--input", kOther, "--store", "s", "--blocks"}), 0);
  EXPECT_NE(err_.str().find("store s: grid 40x36x32 uint8 differs from the input's 40x36x24"),
            std::string::npos)
      << err_.str();
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "p", "--partitions", "2", "--no-blocks"}), 0)
      << err_.str();
  expect_error({"--input", kInput, "--store", "p", "--blocks"},
               "store p is split into 2 partitions: --blocks adds block files to a step of a plain store");
}

}  // namespace
}  // namespace voxstore
