// `voxstore extract` end to end on an in-memory file system (tools/extract_command.cc): the box it
// writes, read back through the NRRD reader, is the box of the ingested volume; the raw output alone
// holds the same samples; and bad arguments are one line.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/render/test_volumes.h"
#include "tools/command.h"

namespace voxstore {
namespace {

class ExtractCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    values_ = testing::WavyField(kDims);
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), kInput, std::string(values_.begin(), values_.end())).ok());
    ASSERT_EQ(Run({"ingest", "--input", kInput, "--store", "s"}), 0) << err_.str();
  }
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  std::string Crop(int64_t x0, int64_t y0, int64_t z0, int64_t x1, int64_t y1, int64_t z1) const {
    std::string out;
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = y0; y < y1; ++y)
        for (int64_t x = x0; x < x1; ++x) out += static_cast<char>(values_[(z * kDims.y + y) * kDims.x + x]);
    return out;
  }
  static constexpr Dims kDims{40, 36, 32};
  static constexpr char kInput[] = "v_40x36x32_uint8.raw";
  std::vector<uint8_t> values_;
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(ExtractCommandTest, WritesTheBoxAsRawAndNrrdThatReadBackExactly) {
  ASSERT_EQ(Run({"extract", "--store", "s", "--box", "3,5,7:40,20,31", "--out", "b.nhdr"}), 0) << err_.str();
  EXPECT_EQ(out_.str(), "wrote b.raw (37x15x24 uint8, 13320 bytes) + b.nhdr\n");
  EXPECT_EQ(ReadFileToString(fs_.get(), "b.raw").value(), Crop(3, 5, 7, 40, 20, 31));
  // The header describes the samples: ingesting it gives a store whose whole box is the same bytes.
  ASSERT_EQ(Run({"ingest", "--input", "b.nhdr", "--store", "sb"}), 0) << err_.str();
  ASSERT_EQ(Run({"extract", "--store", "sb", "--box", "0,0,0:37,15,24", "--out", "again.raw"}), 0) << err_.str();
  EXPECT_EQ(ReadFileToString(fs_.get(), "again.raw").value(), Crop(3, 5, 7, 40, 20, 31));
  EXPECT_FALSE(fs_->FileExists("again.nhdr"));
}

TEST_F(ExtractCommandTest, BadArgumentsAreOneLine) {
  auto expect_error = [&](std::vector<std::string> args, const std::string& message) {
    args.insert(args.begin(), "extract");
    EXPECT_NE(Run(args), 0);
    EXPECT_EQ(err_.str(), "voxstore extract: " + message + "\n");
  };
  expect_error({"--store", "s", "--box", "0,0,0:41,36,32", "--out", "b.raw"},
               "box 0,0,0:41,36,32: expected 0 <= lo < hi <= 40x36x32 on every axis");
  expect_error({"--store", "s", "--box", "0,0:1,1", "--out", "b.raw"},
               "--box '0,0:1,1': expected x0,y0,z0:x1,y1,z1 (x1, y1, z1 excluded)");
  expect_error({"--store", "s", "--box", "0,0,0:1,1,1", "--out", "b.png"},
               "--out 'b.png': expected a path ending in .nhdr or .raw");
  expect_error({"--store", "s", "--timestep", "4", "--box", "0,0,0:1,1,1", "--out", "b.raw"},
               "store s: no time step 4 (has 0)");
  EXPECT_FALSE(fs_->FileExists("b.raw"));
}

}  // namespace
}  // namespace voxstore
