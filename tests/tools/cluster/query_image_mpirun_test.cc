// `voxstore query --image` end to end: one process on a plain store, and p ranks (under mpirun, and
// as threads of one process) on stores partitioned p ways, give the same image pixel for pixel, and
// --json reports the rasterization and compositing seconds, per rank when there are several.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "render/image.h"
#include "tests/support/test_support.h"
#include "tests/tools/cluster/mpirun.h"

namespace voxstore {
namespace {

using testing::RunCommand;

class QueryImageMpirunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Run("synth --kind marschner-lobb --dims 41,41,41 --out " + dir_.File("ml.raw"));
    Run("ingest --input " + dir_.File("ml.nhdr") + " --store " + dir_.File("plain"));
    for (int p = 2; p <= 4; ++p) {
      Run("ingest --input " + dir_.File("ml.nhdr") + " --store " + Store(p) + " --partitions " +
          std::to_string(p));
    }
    ASSERT_TRUE(WriteFileAtomically(DefaultFileSystem(), dir_.File("cam.json"),
                                    R"({"eye":[70,-50,60], "center":[20,20,20], "up":[0,0,1], )"
                                    R"("fovy_deg":35, "width":201, "height":151})")
                    .ok());
  }

  std::string Store(int partitions) const {
    return partitions == 1 ? dir_.File("plain") : dir_.File("part" + std::to_string(partitions));
  }
  std::string Query(int partitions, const std::string& image) const {
    return testing::VoxstoreBinary() + " query --iso 128 --store " + Store(partitions) + " --image " +
           dir_.File(image) + " --camera " + dir_.File("cam.json");
  }
  void Run(const std::string& args) {
    std::string output;
    ASSERT_EQ(RunCommand(testing::VoxstoreBinary() + " " + args + " 2>&1", &output), 0) << args << "\n" << output;
  }
  Image Read(const std::string& image) const {
    auto read = render::ReadExr(DefaultFileSystem(), dir_.File(image));
    EXPECT_TRUE(read.ok()) << read.status().message();
    return read.ok() ? std::move(*read) : Image();
  }

  testing::ScratchDir dir_;
};

TEST_F(QueryImageMpirunTest, RanksAsThreadsGiveTheSingleProcessImage) {
  std::string output;
  ASSERT_EQ(RunCommand(Query(1, "single.exr") + " 2>&1", &output), 0) << output;
  const Image single = Read("single.exr");
  size_t covered = 0;
  for (float z : single.depth) covered += z != std::numeric_limits<float>::infinity();
  EXPECT_GT(covered, 2000u);
  for (int p = 2; p <= 4; ++p) {
    const std::string image = "threads" + std::to_string(p) + ".exr";
    ASSERT_EQ(RunCommand(Query(p, image) + " 2>&1", &output), 0) << output;
    const Image ranks = Read(image);
    EXPECT_EQ(ranks.depth, single.depth) << p << " ranks";
    EXPECT_EQ(ranks.rgba, single.rgba) << p << " ranks";
  }
}

TEST_F(QueryImageMpirunTest, MpirunRanksGiveTheSingleProcessImage) {
  VOXSTORE_REQUIRE_MPIRUN();
  std::string output;
  ASSERT_EQ(RunCommand(Query(1, "single.exr") + " 2>&1", &output), 0) << output;
  const Image single = Read("single.exr");
  for (int p = 1; p <= 4; ++p) {
    const std::string image = "mpi" + std::to_string(p) + ".exr";
    ASSERT_EQ(RunCommand(testing::Mpirun(p) + Query(p, image) + " 2>&1", &output), 0) << output;
    const Image ranks = Read(image);
    EXPECT_EQ(ranks.depth, single.depth) << p << " ranks";
    EXPECT_EQ(ranks.rgba, single.rgba) << p << " ranks";
  }
}

TEST_F(QueryImageMpirunTest, ImageFlagErrorsAreOneLine) {
  std::string output;
  EXPECT_NE(RunCommand(testing::VoxstoreBinary() + " query --iso 128 --store " + Store(1) + " --image " +
                           dir_.File("x.png") + " 2>&1",
                       &output),
            0);
  EXPECT_EQ(output, "voxstore query: --image and --camera: give both or neither\n");
  EXPECT_NE(RunCommand(Query(1, "x.png") + " --iso 100,128 2>&1", &output), 0);
}

// The one JSON line of `output` (other lines may be launcher warnings); discarded unless exactly one.
nlohmann::json OnlyJsonLine(const std::string& output) {
  std::istringstream in(output);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '{') lines.push_back(line);
  }
  return lines.size() == 1 ? nlohmann::json::parse(lines[0], nullptr, false)
                           : nlohmann::json(nlohmann::json::value_t::discarded);
}

// The totals' image seconds are the slowest rank's; every rank reports both.
void ExpectImageSeconds(const nlohmann::json& j, int ranks) {
  ASSERT_EQ(j["ranks"].size(), static_cast<size_t>(ranks)) << j;
  double rasterization = 0, compositing = 0;
  for (const auto& rank : j["ranks"]) {
    ASSERT_TRUE(rank["seconds"].contains("rasterization")) << j;
    ASSERT_TRUE(rank["seconds"].contains("compositing")) << j;
    rasterization = std::max(rasterization, rank["seconds"]["rasterization"].get<double>());
    compositing = std::max(compositing, rank["seconds"]["compositing"].get<double>());
  }
  EXPECT_EQ(j["seconds"]["rasterization"].get<double>(), rasterization) << j;
  EXPECT_EQ(j["seconds"]["compositing"].get<double>(), compositing) << j;
}

TEST_F(QueryImageMpirunTest, JsonReportsRasterizationAndCompositingSeconds) {
  std::string output;
  ASSERT_EQ(RunCommand(Query(1, "single.exr") + " --json 2>&1", &output), 0) << output;
  nlohmann::json j = OnlyJsonLine(output);
  ASSERT_FALSE(j.is_discarded()) << output;
  EXPECT_GE(j["seconds"]["rasterization"].get<double>(), 0) << j;
  EXPECT_EQ(j["seconds"]["compositing"].get<double>(), 0) << "one process composites nothing: " << j;
  ASSERT_EQ(RunCommand(testing::VoxstoreBinary() + " query --iso 128 --store " + Store(1) + " --json 2>&1", &output), 0);
  j = OnlyJsonLine(output);
  EXPECT_FALSE(j["seconds"].contains("rasterization")) << "no image, no image seconds: " << j;

  ASSERT_EQ(RunCommand(Query(3, "threads3.exr") + " --json 2>&1", &output), 0) << output;
  ExpectImageSeconds(OnlyJsonLine(output), 3);
  if (!testing::MpirunUnavailable().empty()) return;
  ASSERT_EQ(RunCommand(testing::Mpirun(2) + Query(2, "mpi2.exr") + " --json 2>&1", &output), 0) << output;
  ExpectImageSeconds(OnlyJsonLine(output), 2);
}

}  // namespace
}  // namespace voxstore
