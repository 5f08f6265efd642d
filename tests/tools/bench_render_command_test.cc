// `voxstore bench render` on a small synthetic store (tools/bench_render_command.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/image.h"
#include "tests/render/test_volumes.h"
#include "tools/command.h"

namespace voxstore {
namespace {

class BenchRenderCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Dims d{40, 36, 32};
    const auto values = testing::WavyField(d, 3);
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), "v_40x36x32_uint8.raw", std::string(values.begin(), values.end())).ok());
    ASSERT_EQ(Run({"ingest", "--input", "v_40x36x32_uint8.raw", "--store", "s"}), 0) << err_.str();
  }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  // Lines of out_ that start with `prefix`.
  std::vector<std::string> Lines(const std::string& prefix) const {
    std::vector<std::string> lines;
    std::istringstream in(out_.str());
    for (std::string line; std::getline(in, line);) {
      if (line.rfind(prefix, 0) == 0) lines.push_back(line);
    }
    return lines;
  }
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(BenchRenderCommandTest, PrintsTheTablesForEverySizeViewAndThreadCount) {
  ASSERT_EQ(Run({"bench", "render", "--store", "s", "--iso", "131.5", "--sizes", "24,32", "--threads", "1,2", "--ks",
                 "4,22", "--repeats", "1"}),
            0)
      << err_.str();
  const std::string text = out_.str();
  EXPECT_NE(text.find("Tables 5.5/5.6"), std::string::npos) << text;
  EXPECT_NE(text.find("Table 5.10"), std::string::npos) << text;
  EXPECT_NE(text.find("Figure 5.4"), std::string::npos) << text;
  // Tables 5.5/5.6: 2 sizes × 2 view kinds × 2 thread counts; 5.10 and the sweep: 2 × 2 each.
  EXPECT_EQ(Lines("| 24² | far | ").size(), 2u + 1u + 1u) << text;
  EXPECT_EQ(Lines("| 32² | close | ").size(), 2u + 1u + 1u) << text;
  EXPECT_EQ(Lines("| size | view | k=0 | k=4 | k=22 |").size(), 1u) << text;
}

TEST_F(BenchRenderCommandTest, PrintsJsonPairsAndFailsOnBadArguments) {
  ASSERT_EQ(Run({"bench", "render", "--store", "s", "--iso", "131.5", "--sizes", "24", "--threads", "1,2", "--views",
                 "far", "--repeats", "1", "--json"}),
            0)
      << err_.str();
  std::istringstream in(out_.str());
  int pairs = 0, scaling = 0;
  for (std::string line; std::getline(in, line); ++pairs) {
    const auto j = nlohmann::json::parse(line);
    for (const char* key : {"name", "baseline", "ours", "unit", "ratio"}) EXPECT_TRUE(j.contains(key)) << line;
    EXPECT_GT(j["baseline"].get<double>(), 0) << line;
    scaling += j["name"].get<std::string>().find("threads 1->2") != std::string::npos;
  }
  EXPECT_EQ(pairs, 2 * 2 + 1);  // fps and steps per thread count, one scaling pair
  EXPECT_EQ(scaling, 1);
  EXPECT_EQ(Run({"bench", "render", "--store", "s", "--iso", "131.5", "--threads", "0"}), 1);
  EXPECT_NE(err_.str().find("--threads"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"bench", "render", "--store", "s", "--iso", "300"}), 1);
  EXPECT_EQ(err_.str(), "voxstore bench render: isovalue 300: outside the range of uint8 (0..255)\n");
}

// The bench fails when a configuration hits other pixels than the octree caster; here it passed,
// so check the same property independently for one of its views with the render command.
TEST_F(BenchRenderCommandTest, HybridAndOctreeHitTheSamePixels) {
  std::vector<float> depth[2];
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(Run({"render", "--store", "s", "--timestep", "0", "--iso", "131.5", "--view", "close", "--phi", "75",
                   "--theta", "45", "--size", "32x32", "--k", i ? "22" : "0", "--out", "o.exr"}),
              0)
        << err_.str();
    depth[i] = render::ReadExr(fs_.get(), "o.exr")->depth;
  }
  EXPECT_EQ(depth[0], depth[1]);
  EXPECT_GT(std::count_if(depth[0].begin(), depth[0].end(), [](float z) { return std::isfinite(z); }), 0);
}

}  // namespace
}  // namespace voxstore
