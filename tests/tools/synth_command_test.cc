// voxstore synth, run in-process on the in-memory file system.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "storage/base/endian.h"
#include "voxstore/file_system.h"
#include "storage/procedural/procedural_source.h"
#include "tools/command.h"

namespace voxstore::tools {
namespace {

class SynthCommandTest : public ::testing::Test {
 protected:
  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    CommandContext ctx{fs_.get(), out_, err_, false};
    std::vector<std::string> full = {"synth"};
    full.insert(full.end(), args.begin(), args.end());
    return RunVoxstore(full, ctx);
  }
  std::string Read(const std::string& path) {
    auto data = ReadFileToString(fs_.get(), path);
    EXPECT_TRUE(data.ok()) << data.status().message();
    return data.ok() ? *data : std::string();
  }
  // The bytes the procedural source yields, as little-endian samples.
  static std::string Expected(const ProceduralSpec& spec) {
    auto source = MakeProceduralSource(spec);
    EXPECT_TRUE(source.ok());
    std::string bytes(static_cast<size_t>((*source)->info().TotalBytes()), '\0');
    EXPECT_TRUE((*source)->ReadSlices(0, spec.dims.z, bytes.data()).ok());
    const size_t sample = ScalarSize(spec.type);
    if (kNativeEndian != Endian::kLittle) SwapBytesInPlace(bytes.data(), bytes.size() / sample, sample);
    return bytes;
  }
  void ExpectOneErrorLine(const std::string& needle) {
    const std::string err = err_.str();
    EXPECT_EQ(err.rfind("voxstore synth: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(needle), std::string::npos) << err;
  }

  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(SynthCommandTest, WritesRawVolumeAndDetachedHeader) {
  ASSERT_EQ(Run({"--kind", "sphere", "--dims", "8,6,4", "--type", "uint16", "--out", "vol.raw"}), 0)
      << err_.str();
  EXPECT_EQ(out_.str(), "wrote vol.raw (8x6x4 uint16, 384 bytes) + vol.nhdr\n");
  ProceduralSpec spec;
  spec.kind = "sphere";
  spec.dims = {8, 6, 4};
  spec.type = ScalarType::kUint16;
  EXPECT_EQ(Read("vol.raw"), Expected(spec));
  EXPECT_EQ(Read("vol.nhdr"),
            "NRRD0004\n"
            "# procedural sphere 8x6x4 uint16 seed 1 timestep 0 of 270\n"
            "type: uint16\n"
            "dimension: 3\n"
            "sizes: 8 6 4\n"
            "endian: little\n"
            "encoding: raw\n"
            "spacings: 1 1 1\n"
            "data file: vol.raw\n");
  EXPECT_FALSE(fs_->FileExists("vol.raw.tmp"));
  EXPECT_FALSE(fs_->FileExists("vol.nhdr.tmp"));
}

TEST_F(SynthCommandTest, FloatHeaderUsesNrrdTypeName) {
  ASSERT_EQ(Run({"--kind", "marschner-lobb", "--dims", "4x4x4", "--type", "float32", "--out", "ml.raw"}), 0);
  EXPECT_NE(Read("ml.nhdr").find("\ntype: float\n"), std::string::npos);
  EXPECT_EQ(Read("ml.raw").size(), 4u * 4 * 4 * 4);
}

TEST_F(SynthCommandTest, WritesOnePairPerTimestepOfASeries) {
  ASSERT_TRUE(fs_->CreateDirs("series").ok());
  ASSERT_EQ(Run({"--kind", "rmi", "--dims", "16,16,16", "--seed", "9", "--timesteps", "2:4", "--out",
                 "series/v.raw"}),
            0)
      << err_.str();
  EXPECT_EQ(out_.str(),
            "wrote series/v_t0002.raw (16x16x16 uint8, 4096 bytes) + series/v_t0002.nhdr\n"
            "wrote series/v_t0003.raw (16x16x16 uint8, 4096 bytes) + series/v_t0003.nhdr\n"
            "wrote series/v_t0004.raw (16x16x16 uint8, 4096 bytes) + series/v_t0004.nhdr\n");
  auto names = fs_->ListDir("series");
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(*names, (std::vector<std::string>{"v_t0002.nhdr", "v_t0002.raw", "v_t0003.nhdr", "v_t0003.raw",
                                              "v_t0004.nhdr", "v_t0004.raw"}));
  EXPECT_NE(Read("series/v_t0003.nhdr").find("\ndata file: v_t0003.raw\n"), std::string::npos);
  ProceduralSpec spec;
  spec.kind = "rmi";
  spec.dims = {16, 16, 16};
  spec.seed = 9;
  spec.timestep = 3;
  EXPECT_EQ(Read("series/v_t0003.raw"), Expected(spec));
}

TEST_F(SynthCommandTest, TotalTimestepsSetsTheRunLength) {
  ASSERT_EQ(Run({"--kind", "rmi", "--dims", "16,16,16", "--timestep", "9", "--total-timesteps", "10", "--out",
                 "late.raw"}),
            0)
      << err_.str();
  ProceduralSpec spec;
  spec.kind = "rmi";
  spec.dims = {16, 16, 16};
  spec.timestep = 9;
  spec.timesteps = 10;
  EXPECT_EQ(Read("late.raw"), Expected(spec));
}

TEST_F(SynthCommandTest, HelpDocumentsSeriesNaming) {
  ASSERT_EQ(Run({"--help"}), 0);
  EXPECT_NE(out_.str().find("_t0003.raw"), std::string::npos);
}

struct BadInput {
  std::vector<std::string> args;
  std::string message;
};

TEST_F(SynthCommandTest, RejectsBadInputWithOneLineAndNoFiles) {
  ASSERT_TRUE(fs_->CreateDirs("d").ok());
  const std::vector<BadInput> cases = {
      {{"--kind", "cube", "--dims", "8,8,8", "--out", "d/a.raw"}, "procedural kind 'cube'"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--type", "int64", "--out", "d/a.raw"}, "--type 'int64'"},
      {{"--kind", "rmi", "--dims", "8,1,8", "--out", "d/a.raw"}, "at least 2"},
      {{"--kind", "rmi", "--dims", "8,8", "--out", "d/a.raw"}, "expected X,Y,Z"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--out", "d/a.vol"}, "ending in .raw"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--timesteps", "5:2", "--out", "d/a.raw"}, "timesteps"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--timesteps", "268:270", "--out", "d/a.raw"},
       "--total-timesteps 270"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--timestep", "300", "--out", "d/a.raw"}, "timestep 300 outside"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--timestep", "1", "--timesteps", "1:2", "--out", "d/a.raw"},
       "not both"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--out", "missing/a.raw"}, "missing"},
      {{"--dims", "8,8,8", "--out", "d/a.raw"}, "kind"},
      {{"--kind", "rmi", "--dims", "8,8,8", "--seed", "x", "--out", "d/a.raw"}, "seed"},
  };
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.message);
    EXPECT_NE(Run(c.args), 0);
    ExpectOneErrorLine(c.message);
    EXPECT_EQ(out_.str(), "");
  }
  auto names = fs_->ListDir("d");
  ASSERT_TRUE(names.ok());
  EXPECT_TRUE(names->empty());
}

}  // namespace
}  // namespace voxstore::tools
