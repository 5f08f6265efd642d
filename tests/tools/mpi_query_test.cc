// `voxstore query` on a partitioned store as users run it: under the real mpirun with p = 1..4 ranks
// (and, without mpirun, with the ranks as threads): the union of the pieces and the gathered mesh
// equal the single-process mesh, rank 0 prints the balance line, and a missing partition, a corrupt
// partition or a rank count other than the partition count fails every rank with one line, no
// pieces index and no gathered mesh left behind, and no hang.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "query/ply_reader.h"
#include "tests/query/mesh_checks.h"
#include "tests/support/test_support.h"
#include "tests/tools/cluster/mpirun.h"

namespace voxstore {
namespace {

using testing::RunCommand;
using testing::VoxstoreBinary;

Mesh Weld(const Mesh& mesh) {
  Mesh out;
  std::map<std::tuple<float, float, float>, uint32_t> index;
  std::vector<uint32_t> remap(mesh.vertex_count());
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    auto [it, fresh] = index.emplace(std::make_tuple(mesh.positions[3 * v], mesh.positions[3 * v + 1],
                                                     mesh.positions[3 * v + 2]),
                                     static_cast<uint32_t>(out.vertex_count()));
    if (fresh) out.positions.insert(out.positions.end(), mesh.positions.begin() + 3 * v, mesh.positions.begin() + 3 * v + 3);
    remap[v] = it->second;
  }
  for (uint32_t i : mesh.triangles) out.triangles.push_back(remap[i]);
  return out;
}

Mesh ReadMesh(const std::string& path) {
  auto mesh = query::ReadPly(DefaultFileSystem(), path);
  EXPECT_TRUE(mesh.ok()) << mesh.status().message();
  return mesh.ok() ? *mesh : Mesh{};
}

// The union of the pieces a pieces index lists.
Mesh ReadPieces(const std::string& dir, const std::string& index_path, int ranks) {
  std::ifstream in(index_path);
  EXPECT_TRUE(in.good()) << index_path;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  EXPECT_EQ(j.value("ranks", 0), ranks);
  Mesh all;
  for (const auto& piece : j["pieces"]) {
    const Mesh m = ReadMesh(dir + "/" + piece["path"].get<std::string>());
    EXPECT_EQ(m.triangle_count(), piece["triangles"].get<size_t>());
    const uint32_t base = static_cast<uint32_t>(all.vertex_count());
    all.positions.insert(all.positions.end(), m.positions.begin(), m.positions.end());
    for (uint32_t i : m.triangles) all.triangles.push_back(base + i);
  }
  return all;
}

// The one JSON line of `out` (rank 0's; other lines may be launcher warnings); discarded when there
// is none or more than one.
nlohmann::json OnlyJsonLine(const std::string& out) {
  std::istringstream in(out);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '{') lines.push_back(line);
  }
  return lines.size() == 1 ? nlohmann::json::parse(lines[0], nullptr, false) : nlohmann::json(nlohmann::json::value_t::discarded);
}

class MpiQueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string out;
    ASSERT_EQ(Run("synth --kind rmi --dims 56,52,60 --timestep 140 --out " + dir_.File("v.raw"), &out), 0) << out;
    const std::string input = " --input " + dir_.File("v.nhdr") + " --metacell-size 4";
    ASSERT_EQ(Run("ingest --store " + dir_.File("plain") + input, &out), 0) << out;
    for (int p = 2; p <= 4; ++p) {
      ASSERT_EQ(Run("ingest --store " + Store(p) + " --partitions " + std::to_string(p) + input, &out), 0) << out;
    }
    ASSERT_EQ(Run("query --store " + dir_.File("plain") + " --iso 130 --out " + dir_.File("single.ply"), &out), 0)
        << out;
    single_ = Weld(ReadMesh(dir_.File("single.ply")));
    ASSERT_GT(single_.triangle_count(), 1000u);
  }

  int Run(const std::string& args, std::string* out, const std::string& launcher = "") {
    return RunCommand(launcher + VoxstoreBinary() + " " + args + " 2>&1", out);
  }
  std::string Store(int p) { return p == 1 ? dir_.File("plain") : dir_.File(std::string("s") + std::to_string(p)); }

  testing::ScratchDir dir_;
  Mesh single_;
};

TEST_F(MpiQueryTest, PiecesAndGatheredMeshEqualTheSingleProcessMesh) {
  VOXSTORE_REQUIRE_MPIRUN();
  for (int p = 1; p <= 4; ++p) {
    SCOPED_TRACE(std::string("p=") + std::to_string(p));
    const std::string mesh = dir_.File(std::string("m") + std::to_string(p) + ".ply");
    std::string out;
    ASSERT_EQ(Run("query --store " + Store(p) + " --iso 130 --json --out " + mesh, &out, testing::Mpirun(p)), 0) << out;
    const nlohmann::json j = OnlyJsonLine(out);
    ASSERT_FALSE(j.is_discarded()) << out;
    EXPECT_EQ(j["ranks"].size(), static_cast<size_t>(p));
    EXPECT_EQ(j["triangles"].get<size_t>(), single_.triangle_count());
    EXPECT_LE(j["balance"]["max_minus_min"].get<double>(), j["balance"]["bound"].get<double>());
    EXPECT_TRUE(query::testing::SameMesh(single_, Weld(ReadPieces(dir_.path(), mesh + ".pieces.json", p))));

    const std::string gathered = dir_.File(std::string("g") + std::to_string(p) + ".ply");
    ASSERT_EQ(Run("query --store " + Store(p) + " --iso 130 --gather --out " + gathered, &out, testing::Mpirun(p)), 0) << out;
    EXPECT_TRUE(query::testing::SameMesh(single_, Weld(ReadMesh(gathered))));
    for (int r = 0; r < p; ++r) {
      EXPECT_FALSE(std::filesystem::exists(gathered + "." + std::to_string(r) + ".piece.tmp"));
    }
  }
}

TEST_F(MpiQueryTest, WithoutMpirunThreadsAnswerForThePartitions) {
  std::string out;
  ASSERT_EQ(Run("query --store " + Store(3) + " --iso 130 --out " + dir_.File("t.ply"), &out), 0) << out;
  EXPECT_TRUE(query::testing::SameMesh(single_, Weld(ReadPieces(dir_.path(), dir_.File("t.ply.pieces.json"), 3))));
  ASSERT_EQ(Run("query --store " + Store(3) + " --iso 130 --gather --out " + dir_.File("tg.ply"), &out), 0) << out;
  EXPECT_TRUE(query::testing::SameMesh(single_, Weld(ReadMesh(dir_.File("tg.ply")))));
}

TEST_F(MpiQueryTest, InfoShowsEveryPartitionAndVerifiesThem) {
  std::string out;
  ASSERT_EQ(Run("info --store " + Store(4) + " --json --verify", &out), 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  EXPECT_EQ(j["partitions"], 4);
  EXPECT_EQ(j["partition_dirs"].size(), 4u);
  const auto& step = j["timesteps"][0];
  uint64_t sum = 0;
  for (const auto& n : step["partition_metacells"]) sum += n.get<uint64_t>();
  EXPECT_EQ(sum, step["metacells"].get<uint64_t>());
  // Other partition directories than the recorded ones are refused.
  std::string ingest = "ingest --partitions 2 --partition-dirs a,b --metacell-size 4 --store ";
  ingest += Store(2);
  ingest += " --input ";
  ingest += dir_.File("v.nhdr");
  EXPECT_NE(Run(ingest, &out), 0);
  EXPECT_NE(out.find("records other partition directories than requested"), std::string::npos) << out;
}

// Every rank exits non-zero and prints `line`; nothing is left as if complete.
void ExpectEveryRankFails(const std::string& out, int status, const std::string& line, int ranks,
                          const std::string& mesh) {
  EXPECT_NE(status, 0) << out;
  size_t count = 0;
  for (size_t at = out.find(line); at != std::string::npos; at = out.find(line, at + 1)) ++count;
  EXPECT_EQ(count, static_cast<size_t>(ranks)) << out;
  EXPECT_EQ(out.find("within"), std::string::npos) << "a rank timed out instead of failing: " << out;
  EXPECT_FALSE(std::filesystem::exists(mesh + ".pieces.json"));
  EXPECT_FALSE(std::filesystem::exists(mesh));
  for (int r = 0; r < ranks; ++r) {
    EXPECT_FALSE(std::filesystem::exists(mesh.substr(0, mesh.size() - 4) + "." + std::to_string(r) + ".ply"));
  }
}

TEST_F(MpiQueryTest, RankCountOtherThanPartitionsFailsEveryRank) {
  VOXSTORE_REQUIRE_MPIRUN();
  std::string out;
  const std::string mesh = dir_.File("x.ply");
  const int status = Run("query --store " + Store(3) + " --iso 130 --out " + mesh, &out, testing::Mpirun(2));
  ExpectEveryRankFails(out, status, "voxstore query: rank 0: store " + Store(3) + " has 3 partition(s); run 3 rank(s), not 2",
                       2, mesh);
}

TEST_F(MpiQueryTest, MissingPartitionFailsEveryRank) {
  VOXSTORE_REQUIRE_MPIRUN();
  std::filesystem::rename(Store(3) + "/part-001", dir_.File("moved"));
  std::string out;
  const std::string mesh = dir_.File("y.ply");
  const int status = Run("query --store " + Store(3) + " --iso 130 --gather --out " + mesh, &out, testing::Mpirun(3));
  ExpectEveryRankFails(out, status, "voxstore query: rank 1: store " + Store(3) + ": partition 1 (" + Store(3) +
                                        "/part-001): " + Store(3) + "/part-001: not a voxstore store",
                       3, mesh);
}

TEST_F(MpiQueryTest, CorruptPartitionFailsEveryRank) {
  VOXSTORE_REQUIRE_MPIRUN();
  std::string bricks;
  for (const auto& e : std::filesystem::recursive_directory_iterator(Store(2) + "/part-001")) {
    if (e.path().filename() == "bricks") bricks = e.path();
  }
  ASSERT_FALSE(bricks.empty());
  {
    std::fstream f(bricks, std::ios::in | std::ios::out | std::ios::binary);
    const auto size = std::filesystem::file_size(bricks);
    for (uint64_t at = 100; at < size / 2; at += 101) {
      f.seekp(static_cast<std::streamoff>(at));
      f.put('\x5a');
    }
  }
  std::string out;
  const std::string mesh = dir_.File("z.ply");
  const int status = Run("query --store " + Store(2) + " --iso 130 --out " + mesh, &out, testing::Mpirun(2));
  ExpectEveryRankFails(out, status, "voxstore query: rank 1: ", 2, mesh);
}

}  // namespace
}  // namespace voxstore
