// `voxstore render` end to end on an in-memory file system (tools/render_command.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/image.h"
#include "tests/render/test_volumes.h"
#include "tools/command.h"

namespace voxstore {
namespace {

class RenderCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Dims d{40, 36, 32};
    const auto values = testing::WavyField(d);
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), "v_40x36x32_uint8.raw",
                                    std::string(values.begin(), values.end()))
                    .ok());
  }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(RenderCommandTest, WritesAnExrWithDepthAndPrintsTheDesignJsonKeys) {
  ASSERT_EQ(Run({"render", "--input", "v_40x36x32_uint8.raw", "--mode", "iso", "--iso", "131.5", "--view", "far",
                 "--phi", "45", "--theta", "22.5", "--size", "48x40", "--out", "o.exr", "--threads", "2", "--json"}),
            0)
      << err_.str();
  const auto j = nlohmann::json::parse(out_.str());
  for (const char* key : {"mode", "width", "height", "k", "threads", "seconds", "rays", "rays_without_hit",
                          "traversal_steps", "composition_steps", "lists_full", "per_thread"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["mode"], "iso");
  EXPECT_EQ(j["k"], 22);
  EXPECT_EQ(j["per_thread"].size(), 2u);
  for (const char* key : {"phase1", "phase2", "total"}) EXPECT_TRUE(j["seconds"].contains(key)) << key;
  auto image = render::ReadExr(fs_.get(), "o.exr");
  ASSERT_TRUE(image.ok()) << image.status().message();
  EXPECT_EQ(image->width, 48);
  EXPECT_EQ(image->height, 40);
  int64_t hits = 0;
  for (size_t p = 0; p < image->depth.size(); ++p) {
    if (std::isfinite(image->depth[p])) {
      ++hits;
      EXPECT_EQ(image->rgba[4 * p + 3], 1.0f);
    } else {
      EXPECT_TRUE(std::isinf(image->depth[p]) && image->depth[p] > 0);
    }
  }
  EXPECT_EQ(hits, j["rays"].get<int64_t>() - j["rays_without_hit"].get<int64_t>());

  // The octree baseline (k = 0) gives the same depth image.
  ASSERT_EQ(Run({"render", "--input", "v_40x36x32_uint8.raw", "--iso", "131.5", "--view", "far", "--size", "48x40",
                 "--out", "k0.exr", "--k", "0", "--block", "4"}),
            0)
      << err_.str();
  EXPECT_EQ(render::ReadExr(fs_.get(), "k0.exr")->depth, image->depth);
}

TEST_F(RenderCommandTest, ReadsACameraFileAndWritesPng) {
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), "cam.json",
                                  R"({"eye":[100,-60,70], "center":[20,18,16], "up":[0,0,1], "fovy_deg":35,)"
                                  R"( "width":32, "height":24})")
                  .ok());
  ASSERT_EQ(Run({"render", "--input", "v_40x36x32_uint8.raw", "--iso", "100", "--camera", "cam.json", "--out",
                 "o.png", "--stats"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("render iso 32x24"), std::string::npos) << out_.str();
  EXPECT_TRUE(fs_->FileExists("o.png"));
}

TEST_F(RenderCommandTest, RepeatRendersTheSameFrameOnAWarmCache) {
  ASSERT_EQ(Run({"render", "--input", "v_40x36x32_uint8.raw", "--iso", "131.5", "--view", "far", "--size", "48x40",
                 "--out", "once.exr", "--json"}),
            0)
      << err_.str();
  const auto once = nlohmann::json::parse(out_.str());
  ASSERT_EQ(Run({"render", "--input", "v_40x36x32_uint8.raw", "--iso", "131.5", "--view", "far", "--size", "48x40",
                 "--out", "thrice.exr", "--repeat", "3", "--json"}),
            0)
      << err_.str();
  const auto thrice = nlohmann::json::parse(out_.str());
  EXPECT_EQ(once["frame_seconds"].size(), 1u);
  ASSERT_EQ(thrice["frame_seconds"].size(), 3u);
  EXPECT_EQ(thrice["frame_seconds"][2], thrice["seconds"]["total"]);
  // The later frames find every block they need in the cache: only the first one misses. (The
  // totals are the frames' sums; the prefetcher may still read listed blocks no ray reached.)
  const auto& misses = thrice["frame_cache_misses"];
  ASSERT_EQ(misses.size(), 3u);
  EXPECT_GT(misses[0].get<int64_t>(), 0);
  EXPECT_EQ(misses[1], 0) << thrice.dump();
  EXPECT_EQ(misses[2], 0) << thrice.dump();
  EXPECT_EQ(misses[0].get<int64_t>(), thrice["cache"]["misses"].get<int64_t>());
  EXPECT_EQ(thrice["cache"]["evictions"], 0);
  EXPECT_EQ(thrice["traversal_steps"], once["traversal_steps"]);
  EXPECT_EQ(render::ReadExr(fs_.get(), "thrice.exr")->depth, render::ReadExr(fs_.get(), "once.exr")->depth);
}

TEST_F(RenderCommandTest, APartitionedStoreRendersLikeAPlainOne) {
  const std::string input = "v_40x36x32_uint8.raw";
  ASSERT_EQ(Run({"ingest", "--input", input, "--store", "plain", "--timestep", "0"}), 0) << err_.str();
  ASSERT_EQ(Run({"ingest", "--input", input, "--store", "split", "--timestep", "0", "--partitions", "2"}), 0)
      << err_.str();
  for (const char* store : {"plain", "split"}) {
    ASSERT_EQ(Run({"render", "--store", store, "--timestep", "0", "--iso", "131.5", "--view", "far", "--size",
                   "48x40", "--out", std::string(store) + ".exr"}),
              0)
        << store << ": " << err_.str();
  }
  auto plain = render::ReadExr(fs_.get(), "plain.exr");
  auto split = render::ReadExr(fs_.get(), "split.exr");
  ASSERT_TRUE(plain.ok() && split.ok());
  EXPECT_EQ(split->depth, plain->depth);
  EXPECT_EQ(split->rgba, plain->rgba);
  EXPECT_NE(Run({"render", "--store", "split", "--timestep", "3", "--iso", "131.5", "--view", "far", "--out",
                 "o.png"}),
            0);
  EXPECT_EQ(err_.str(), "voxstore render: store split: no time step 3 (has 0)\n");
}

TEST_F(RenderCommandTest, RejectsBadArgumentsWithOneLine) {
  const std::string input = "v_40x36x32_uint8.raw";
  auto expect_error = [&](std::vector<std::string> args, const std::string& message) {
    args.insert(args.begin(), "render");
    EXPECT_NE(Run(args), 0);
    EXPECT_EQ(err_.str(), "voxstore render: " + message + "\n");
  };
  expect_error({"--input", input, "--iso", "300", "--view", "far", "--out", "o.png"},
               "isovalue 300: outside the range of uint8 (0..255)");
  expect_error({"--input", input, "--iso", "30", "--view", "far", "--out", "o.tif"},
               "o.tif: output must end in .png or .exr");
  expect_error({"--input", input, "--iso", "30", "--out", "o.png"}, "--camera or --view: give exactly one");
  expect_error({"--input", input, "--iso", "30", "--view", "side", "--out", "o.png"},
               "view 'side': expected far or close");
  expect_error({"--input", input, "--iso", "30", "--view", "far", "--size", "big", "--out", "o.png"},
               "--size big: expected WxH, e.g. 1024x1024");
  expect_error({"--input", input, "--iso", "30", "--view", "far", "--block", "16", "--out", "o.png"},
               "--block 16: expected auto, 4 or 8");
  expect_error({"--input", input, "--iso", "30", "--view", "far", "--mode", "mip", "--out", "o.png"},
               "--mode mip: expected iso or dvr");
  expect_error({"--input", input, "--iso", "30", "--view", "far", "--repeat", "0", "--out", "o.png"},
               "--repeat 0: expected >= 1");
}

}  // namespace
}  // namespace voxstore
