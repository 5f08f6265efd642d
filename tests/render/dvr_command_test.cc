// `voxstore render --mode dvr` end to end on an in-memory file system (tools/render_command.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/image.h"
#include "tests/render/test_volumes.h"
#include "tools/command.h"

namespace voxstore {
namespace {

class DvrCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Dims d{40, 36, 32};
    const auto values = testing::WavyField(d, 6);
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), kInput, std::string(values.begin(), values.end())).ok());
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), "tf.json",
                                    R"({"type":"2d","widgets":[
        {"kind":"gaussian","center":[170,20],"width":[12,15],"color":[1,0.5,0.2],"opacity":0.6},
        {"kind":"box","value":[60,90],"gradient":[0,1e9],"color":[0.2,0.4,1],"opacity":0.05}]})")
                    .ok());
  }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  std::vector<std::string> Args(std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", "--input", kInput, "--mode", "dvr", "--view", "far", "--size", "48x40"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  static constexpr const char* kInput = "v_40x36x32_uint8.raw";
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(DvrCommandTest, RendersATwoDTransferFunctionAndPrintsTheStatistics) {
  ASSERT_EQ(Run(Args({"--tf", "tf.json", "--ert", "1", "--threads", "2", "--out", "a.exr", "--json"})), 0)
      << err_.str();
  const auto j = nlohmann::json::parse(out_.str());
  EXPECT_EQ(j["mode"], "dvr");
  EXPECT_EQ(j["k"], 55);
  for (const char* key : {"width", "height", "threads", "seconds", "rays", "rays_without_hit", "traversal_steps",
                          "composition_steps", "composition_steps_beyond_k", "esl_efficiency", "lists_full",
                          "per_thread"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["composition_steps"].get<int64_t>(), 0);
  auto hybrid = render::ReadExr(fs_.get(), "a.exr");
  ASSERT_TRUE(hybrid.ok());
  // The k = 0 baseline gives the same image.
  ASSERT_EQ(Run(Args({"--tf", "tf.json", "--ert", "1", "--k", "0", "--out", "b.exr", "--json"})), 0) << err_.str();
  auto baseline = render::ReadExr(fs_.get(), "b.exr");
  ASSERT_TRUE(baseline.ok());
  double diff = 0, alpha = 0;
  for (size_t n = 0; n < hybrid->rgba.size(); ++n) {
    diff = std::max(diff, double(std::abs(hybrid->rgba[n] - baseline->rgba[n])));
    alpha = std::max(alpha, double(hybrid->rgba[n]));
  }
  EXPECT_LE(diff, 1.0 / 255);
  EXPECT_GT(alpha, 0.1);
  EXPECT_EQ(nlohmann::json::parse(out_.str())["composition_steps"], j["composition_steps"]);
}

TEST_F(DvrCommandTest, AutoBlockSizeIsEightInCloseViewsToo) {
  std::vector<std::string> args = {"render", "--input", kInput, "--mode", "dvr", "--view", "close", "--size", "512x512",
                                   "--tf", "preset:rmi", "--out", "c.png", "--json"};
  ASSERT_EQ(Run(args), 0) << err_.str();
  EXPECT_EQ(nlohmann::json::parse(out_.str())["block_size"], 8);
  // The isosurface caster picks 4 for the same view (§5.3.2).
  args[4] = "iso";
  args[9] = "--iso";
  args[10] = "128";
  ASSERT_EQ(Run(args), 0) << err_.str();
  EXPECT_EQ(nlohmann::json::parse(out_.str())["block_size"], 4);
}

TEST_F(DvrCommandTest, PresetsPreintegrationAndShading) {
  ASSERT_EQ(Run(Args({"--tf", "preset:rmi", "--shading", "--out", "p.png", "--stats"})), 0) << err_.str();
  EXPECT_NE(out_.str().find("render dvr 48x40"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("ESL efficiency"), std::string::npos) << out_.str();
  EXPECT_TRUE(fs_->FileExists("p.png"));
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), "one.json", R"({"type":"1d","points":[[100,1,1,1,0],[180,1,0.8,0.5,0.4]]})")
                  .ok());
  EXPECT_EQ(Run(Args({"--tf", "one.json", "--preintegrate", "--step", "1.5", "--out", "q.png"})), 0) << err_.str();
}

TEST_F(DvrCommandTest, RejectsBadArgumentsWithOneLine) {
  auto expect_error = [&](std::vector<std::string> extra, const std::string& message) {
    EXPECT_NE(Run(Args(extra)), 0);
    EXPECT_EQ(err_.str(), "voxstore render: " + message + "\n");
  };
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), "bad.json",
                                  R"({"type":"2d","widgets":[{"kind":"gaussian","center":[1,2,3],"width":[1,1],
                                      "color":[1,1,1],"opacity":1}]})")
                  .ok());
  expect_error({"--out", "o.png"}, "--tf: required with --mode dvr (a JSON file or preset:NAME)");
  expect_error({"--tf", "bad.json", "--out", "o.png"}, "bad.json: widgets[0].center: expected 2 numbers");
  expect_error({"--tf", "preset:lung", "--out", "o.png"},
               "preset:lung: unknown transfer function preset (known: ct-bone, ct-skin, rmi)");
  expect_error({"--tf", "tf.json", "--preintegrate", "--out", "o.png"},
               "preintegrate: needs a 1d transfer function (pre-integration is 1D)");
  expect_error({"--tf", "tf.json", "--step", "0", "--out", "o.png"}, "step: expected a number > 0");
  expect_error({"--tf", "tf.json", "--ert", "1.5", "--out", "o.png"}, "ert: expected a number in (0, 1]");
}

}  // namespace
}  // namespace voxstore
