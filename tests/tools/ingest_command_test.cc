// One copy of the data (tools/ingest_command.cc, render/brick_block_source.h): an ingest writes the
// bricks, the index and the metacell map only, and the renderers page their blocks from the bricks
// with images and depth equal to those from block files built straight from the input volume — for
// every block size, metacell size, a partitioned store, and a step of an earlier version that still
// has its block files. On an in-memory file system.
#include <gtest/gtest.h>

#include <sstream>

#include "index/step/step_metacells.h"
#include "render/block_source.h"
#include "render/image.h"
#include "storage/sources/raw_source.h"
#include <algorithm>
#include "tests/render/test_volumes.h"
#include "tools/command.h"

namespace voxstore {
namespace {

class IngestCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto values = testing::WavyField(Dims{40, 36, 32});
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), kInput, std::string(values.begin(), values.end())).ok());
  }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  // Renders step 0 of `store` (or the input volume when `store` is empty) into an EXR (colour and
  // depth) and reads it back.
  Image Render(const std::string& store, const std::string& mode, const std::string& block) {
    std::vector<std::string> args = {"render", "--mode", mode, "--view", "close", "--phi", "45", "--size", "48x40",
                                     "--block", block, "--out", "frame.exr"};
    if (mode == "iso") args.insert(args.end(), {"--iso", "131.5"});
    if (mode == "dvr") args.insert(args.end(), {"--tf", "preset:rmi"});
    if (store.empty()) {
      args.insert(args.end(), {"--input", kInput});
    } else {
      args.insert(args.end(), {"--store", store, "--timestep", "0"});
    }
    EXPECT_EQ(Run(args), 0) << err_.str();
    auto image = render::ReadExr(fs_.get(), "frame.exr");
    EXPECT_TRUE(image.ok()) << image.status().message();
    return image.ok() ? *image : Image{};
  }
  void ExpectSameFrames(const std::string& store) {
    for (const std::string mode : {"iso", "dvr"}) {
      for (const std::string block : {"4", "8"}) {
        const Image expected = Render("", mode, block);
        const Image got = Render(store, mode, block);
        EXPECT_EQ(got.depth, expected.depth) << store << " " << mode << " " << block;
        EXPECT_EQ(got.rgba, expected.rgba) << store << " " << mode << " " << block;
      }
    }
  }
  // The step directories of `store` (names of its entries starting with 't').
  std::vector<std::string> StepFiles(const std::string& store) {
    auto names = fs_->ListDir(store);
    EXPECT_TRUE(names.ok());
    for (const std::string& name : *names) {
      if (name[0] == 't') return fs_->ListDir(JoinPath(store, name)).value();
    }
    return {};
  }
  static constexpr char kInput[] = "v_40x36x32_uint8.raw";
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(IngestCommandTest, StoresOneCopyAndRendersLikeBlockFilesOfTheInput) {
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "s"}), 0) << err_.str();
  EXPECT_EQ(StepFiles("s"),
            (std::vector<std::string>{"bricks", "gradient_ranges", "histogram", "index", "metacells"}));
  ExpectSameFrames("s");
}

TEST_F(IngestCommandTest, RendersFromBricksOfEveryMetacellSize) {
  for (const std::string m : {"4", "16"}) {
    ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "m" + m, "--metacell-size", m}), 0) << err_.str();
    ExpectSameFrames("m" + m);
  }
}

TEST_F(IngestCommandTest, RendersAPartitionedStoreFromEveryPartitionsBricks) {
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "p", "--partitions", "3"}), 0) << err_.str();
  ExpectSameFrames("p");
}

TEST_F(IngestCommandTest, RendersAStepOfAnEarlierVersionFromItsBlockFiles) {
  ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "old"}), 0) << err_.str();
  // An earlier version's step: block files and spatial indexes of both sizes, no metacell map.
  auto step = index::OpenStepMetacells(fs_.get(), "old", 0);
  ASSERT_TRUE(step.ok()) << step.status().message();
  const std::string dir = ParentDir((*step)->parts[0].bricks->path());
  auto source = OpenRawSource(fs_.get(), kInput, RawLayout{});
  ASSERT_TRUE(source.ok()) << source.status().message();
  const int sizes[] = {4, 8};
  ASSERT_TRUE(render::BuildBlockDirectory(fs_.get(), dir, source->get(), sizes).ok());
  step->reset();
  ASSERT_TRUE(fs_->RemoveFile(JoinPath(dir, "metacells")).ok());
  ExpectSameFrames("old");

  // Without block files either, the step cannot render: one line saying what to do.
  for (const std::string name : {"blocks4.vxb", "blocks8.vxb"}) ASSERT_TRUE(fs_->RemoveFile(JoinPath(dir, name)).ok());
  EXPECT_NE(Run({"render", "--store", "old", "--timestep", "0", "--iso", "100", "--view", "far", "--size", "8x8",
                 "--out", "x.png"}),
            0);
  EXPECT_NE(err_.str().find("written by an earlier voxstore without block files"), std::string::npos) << err_.str();
  const std::string error = err_.str();
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
}

}  // namespace
}  // namespace voxstore
