// `voxstore info --histogram` (tools/info_command.cc): the recorded histogram of a step in --json
// (every bin, counted against the input bytes) and in text, and "not recorded" for a step of an
// earlier version. On an in-memory file system.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "tools/command.h"
#include "voxstore/file_system.h"

namespace voxstore {
namespace {

constexpr char kInput[] = "vol_30x26x21_uint8.raw";

class InfoCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int i = 0; i < 30 * 26 * 21; ++i) input_.push_back(static_cast<char>((i * 7) % 97 + (i % 30 < 9 ? 0 : 100)));
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), kInput, input_).ok());
    ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "s"}), 0) << err_.str();
  }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
  std::string input_;
};

TEST_F(InfoCommandTest, JsonShowsEveryBinOfTheStep) {
  ASSERT_EQ(Run({"info", "--store", "s", "--timestep", "0", "--histogram", "--json"}), 0) << err_.str();
  const auto j = nlohmann::json::parse(out_.str());
  const auto& h = j["timesteps"][0]["histogram"];
  std::vector<uint64_t> expected(256, 0);
  for (char c : input_) ++expected[static_cast<uint8_t>(c)];
  EXPECT_EQ(h["counts"].get<std::vector<uint64_t>>(), expected);
  EXPECT_EQ(h["bins"], 256);
  EXPECT_EQ(h["min"], 0);
  EXPECT_EQ(h["max"], 196);
  EXPECT_GT(j["timesteps"][0]["files"]["histogram"].get<uint64_t>(), 256 * 8);
  EXPECT_GT(j["timesteps"][0]["files"]["gradient_ranges"].get<uint64_t>(), 0);
}

TEST_F(InfoCommandTest, TextShowsMergedRows) {
  ASSERT_EQ(Run({"info", "--store", "s", "--histogram"}), 0) << err_.str();
  const std::string out = out_.str();
  EXPECT_NE(out.find("histogram: 256 bins of width 1 from 0; min 0, max 196"), std::string::npos) << out;
  EXPECT_NE(out.find("      [0, 16) "), std::string::npos) << out;
  EXPECT_NE(out.find("      [240, 256) 0 \n"), std::string::npos) << out;
}

TEST_F(InfoCommandTest, StepOfAnEarlierVersionHasNone) {
  ASSERT_EQ(Run({"info", "--store", "s", "--json"}), 0) << err_.str();
  const std::string dir = nlohmann::json::parse(out_.str())["timesteps"][0]["directory"];
  ASSERT_TRUE(fs_->RemoveFile("s/" + dir + "/histogram").ok());
  ASSERT_EQ(Run({"info", "--store", "s", "--histogram", "--json"}), 0) << err_.str();
  EXPECT_TRUE(nlohmann::json::parse(out_.str())["timesteps"][0]["histogram"].is_null());
  ASSERT_EQ(Run({"info", "--store", "s", "--histogram"}), 0) << err_.str();
  EXPECT_NE(out_.str().find("histogram: not recorded"), std::string::npos) << out_.str();
}

}  // namespace
}  // namespace voxstore
