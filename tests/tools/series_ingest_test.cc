// `voxstore ingest --timesteps`: a time series in one command (tools/series_ingest.h). Each step
// read back from the store equals the file it came from; --resume skips only published steps; a
// step whose grid or type differs is a one-line error naming it, and nothing is ingested. On an
// in-memory file system; the SIGKILL case is series_ingest_kill_test.cc.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "tools/command.h"
#include "voxstore/store.h"

namespace voxstore {
namespace {

constexpr Dims kDims{20, 18, 16};

class SeriesIngestTest : public ::testing::Test {
 protected:
  int Run(std::vector<std::string> args) {
    out_.str("");
    err_.str("");
    tools::CommandContext ctx{fs_.get(), out_, err_};
    return tools::RunVoxstore(args, ctx);
  }
  // A uint16 NRRD (detached header + raw data) of step t: noise seeded by t and `seed`.
  std::string WriteStep(const std::string& dir, int64_t t, uint32_t seed = 0, Dims dims = kDims) {
    std::mt19937 rng(static_cast<uint32_t>(t) * 7919u + seed);
    std::string data(static_cast<size_t>(dims.Voxels() * 2), '\0');
    for (size_t i = 0; i < data.size(); i += 2) {
      const uint16_t v = static_cast<uint16_t>(rng() % 3000);
      data[i] = static_cast<char>(v & 0xff);
      data[i + 1] = static_cast<char>(v >> 8);
    }
    char name[64];
    std::snprintf(name, sizeof(name), "step_%04d", static_cast<int>(t));
    const std::string header = "NRRD0004\ntype: uint16\ndimension: 3\nsizes: " + std::to_string(dims.x) +
                               " " + std::to_string(dims.y) + " " + std::to_string(dims.z) +
                               "\nencoding: raw\nendian: little\ndata file: " + name + ".raw\n";
    EXPECT_TRUE(fs_->CreateDirs(dir).ok());
    EXPECT_TRUE(WriteFileAtomically(fs_.get(), JoinPath(dir, std::string(name) + ".raw"), data).ok());
    EXPECT_TRUE(WriteFileAtomically(fs_.get(), JoinPath(dir, std::string(name) + ".nhdr"), header).ok());
    return data;
  }
  // Every voxel of step t of `store`, as little-endian bytes.
  std::string ReadStep(const std::string& store, int64_t t) {
    auto opened = Store::Open(store, fs_.get());
    EXPECT_TRUE(opened.ok()) << opened.status().message();
    if (!opened.ok()) return "";
    auto step = (*opened)->OpenStep(t);
    EXPECT_TRUE(step.ok()) << step.status().message();
    if (!step.ok()) return "";
    const Dims d = (*step)->info().dims;
    auto box = (*step)->ReadBox(VoxelBox{{0, 0, 0}, {d.x, d.y, d.z}});
    EXPECT_TRUE(box.ok()) << box.status().message();
    std::string out(static_cast<size_t>((*box)->info().TotalBytes()), '\0');
    EXPECT_TRUE((*box)->ReadSlices(0, d.z, out.data()).ok());
    return out;
  }
  std::vector<int64_t> Timesteps(const std::string& store) {
    auto opened = Store::Open(store, fs_.get());
    if (!opened.ok()) return {};
    return (*opened)->Timesteps().value();
  }
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::ostringstream out_, err_;
};

TEST_F(SeriesIngestTest, IngestsEveryStepOfAPatternAsItsOwnTimeStep) {
  std::vector<std::string> data;
  for (int64_t t = 0; t < 6; ++t) data.push_back(WriteStep("run", t));
  ASSERT_EQ(Run({"ingest", "--store", "s", "--input", "run/step_%04d.nhdr", "--timesteps", "1:4"}), 0)
      << err_.str();
  EXPECT_EQ(Timesteps("s"), (std::vector<int64_t>{1, 2, 3, 4}));
  for (int64_t t = 1; t <= 4; ++t) EXPECT_EQ(ReadStep("s", t), data[t]) << "step " << t;
  EXPECT_NE(out_.str().find("ingested 4 time steps (1..4) of run/step_%04d.nhdr into s:"), std::string::npos)
      << out_.str();

  // A stride picks every S-th file, and the step numbers are the files' numbers.
  ASSERT_EQ(Run({"ingest", "--store", "strided", "--input", "run/step_%04d.nhdr", "--timesteps", "0:5:2"}), 0)
      << err_.str();
  EXPECT_EQ(Timesteps("strided"), (std::vector<int64_t>{0, 2, 4}));
  EXPECT_EQ(ReadStep("strided", 4), data[4]);
}

TEST_F(SeriesIngestTest, ReplacesPublishedStepsAndResumeSkipsThem) {
  for (int64_t t = 0; t < 4; ++t) WriteStep("run", t);
  ASSERT_EQ(Run({"ingest", "--store", "s", "--input", "run/step_%04d.nhdr", "--timesteps", "0:1"}), 0)
      << err_.str();
  // New contents for every step: without --resume steps 0 and 1 are replaced.
  std::vector<std::string> fresh;
  for (int64_t t = 0; t < 4; ++t) fresh.push_back(WriteStep("run", t, /*seed=*/99));
  ASSERT_EQ(Run({"ingest", "--store", "s", "--input", "run/step_%04d.nhdr", "--timesteps", "0:1"}), 0)
      << err_.str();
  EXPECT_EQ(ReadStep("s", 0), fresh[0]);
  EXPECT_EQ(ReadStep("s", 1), fresh[1]);

  // With --resume the published steps stay as they are and only the others are read.
  std::vector<std::string> newer;
  for (int64_t t = 0; t < 4; ++t) newer.push_back(WriteStep("run", t, /*seed=*/7));
  ASSERT_EQ(Run({"ingest", "--store", "s", "--input", "run/step_%04d.nhdr", "--timesteps", "0:3", "--resume",
                 "--json"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("\"skipped\":[0,1]"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("\"timesteps\":[2,3]"), std::string::npos) << out_.str();
  EXPECT_EQ(ReadStep("s", 0), fresh[0]);
  EXPECT_EQ(ReadStep("s", 1), fresh[1]);
  EXPECT_EQ(ReadStep("s", 2), newer[2]);
  EXPECT_EQ(ReadStep("s", 3), newer[3]);
  // Everything published: nothing to do, and that is not an error.
  ASSERT_EQ(
      Run({"ingest", "--store", "s", "--input", "run/step_%04d.nhdr", "--timesteps", "0:3", "--resume"}), 0)
      << err_.str();
  EXPECT_NE(out_.str().find("ingested 0 time steps (none)"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("skipped 0..3 (already published)"), std::string::npos) << out_.str();
}

TEST_F(SeriesIngestTest, AStepOfAnotherGridOrTypeIsNamedAndNothingIsIngested) {
  for (int64_t t = 0; t < 4; ++t) WriteStep("run", t);
  WriteStep("run", 2, 0, Dims{20, 18, 15});
  EXPECT_NE(Run({"ingest", "--store", "s", "--input", "run/step_%04d.nhdr", "--timesteps", "0:3"}), 0);
  EXPECT_EQ(
      err_.str(),
      "voxstore ingest: run/step_0002.nhdr: 20x18x15 uint16, expected 20x18x16 uint16 as run/step_0000.nhdr "
      "(every step of a series has the same grid and type)\n");
  EXPECT_TRUE(Timesteps("s").empty());

  // A missing step is named too, before anything is ingested.
  WriteStep("run", 2);
  EXPECT_NE(Run({"ingest", "--store", "s", "--input", "run/step_%04d.nhdr", "--timesteps", "0:5"}), 0);
  EXPECT_EQ(err_.str(), "voxstore ingest: run/step_0004.nhdr: no such file or directory\n");
  EXPECT_TRUE(Timesteps("s").empty());
}

TEST_F(SeriesIngestTest, BadSeriesArgumentsAreOneLine) {
  WriteStep("run", 0);
  auto expect_error = [&](std::vector<std::string> args, const std::string& message) {
    args.insert(args.begin(), {"ingest", "--store", "s"});
    EXPECT_NE(Run(args), 0);
    EXPECT_EQ(err_.str(), "voxstore ingest: " + message + "\n");
  };
  const std::string input = "run/step_%04d.nhdr";
  expect_error({"--input", input, "--timesteps", "3:1"},
               "--timesteps '3:1': the first step is after the last");
  expect_error({"--input", input, "--timesteps", "0:2:0"},
               "--timesteps '0:2:0': the stride must be 1 or more");
  expect_error(
      {"--input", input, "--timesteps", "a:b"},
      "--timesteps 'a:b': expected A:B (A to B inclusive) or A:B:S (every S-th), non-negative integers");
  expect_error({"--input", input, "--timesteps", "0:1000000"},
               "--timesteps '0:1000000': time steps go up to 999999");
  expect_error({"--input", "run/step_%d_%d.nhdr", "--timesteps", "0:1"},
               "--input 'run/step_%d_%d.nhdr': expected one integer conversion such as %d or %03d (e.g. "
               "run/step_%04d.nhdr)");
  expect_error({"--input", input, "--timesteps", "0:1", "--timestep", "3"},
               "--timestep and --timesteps: give one of them");
  expect_error({"--input", "run/step_0000.nhdr", "--resume"}, "--resume: only with --timesteps");
  EXPECT_TRUE(Timesteps("s").empty());
}

}  // namespace
}  // namespace voxstore
