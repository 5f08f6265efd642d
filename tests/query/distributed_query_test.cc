// Distributed queries with ranks as threads (MakeInProcessCommunicators): for p = 1..4 the union
// of the ranks' pieces equals the single-process mesh, the gathered PLY too, the balance figures
// match the pieces, and every fault gives every rank the same one-line error without a hang.
#include "query/distributed_query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <thread>
#include <tuple>

#include "index/partition/span_space_striping.h"
#include "index/step/partitioned_ingest.h"
#include "query/ply_reader.h"
#include "query/ply_writer.h"
#include "storage/procedural/procedural_source.h"
#include "tests/query/mesh_checks.h"

namespace voxstore::query {
namespace {

constexpr std::chrono::milliseconds kTimeout{5000};

// One thread per rank; returns each rank's Status.
std::vector<Status> RunRanks(int p, const std::function<Status(Communicator&)>& fn) {
  auto comms = MakeInProcessCommunicators(p, kTimeout);
  std::vector<Status> out(static_cast<size_t>(p));
  std::vector<std::thread> threads;
  for (int r = 0; r < p; ++r) threads.emplace_back([&, r] { out[r] = fn(*comms[r]); });
  for (auto& t : threads) t.join();
  return out;
}

// Vertices with equal positions merged: pieces repeat the vertices on partition boundaries (and a
// mesh may hold coincident vertices where λ equals a sample value).
Mesh Weld(const Mesh& mesh) {
  Mesh out;
  std::map<std::tuple<float, float, float>, uint32_t> index;
  std::vector<uint32_t> remap(mesh.vertex_count());
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto key = std::make_tuple(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    auto [it, fresh] = index.emplace(key, static_cast<uint32_t>(out.vertex_count()));
    if (fresh) out.positions.insert(out.positions.end(), mesh.positions.begin() + 3 * v, mesh.positions.begin() + 3 * v + 3);
    remap[v] = it->second;
  }
  for (uint32_t i : mesh.triangles) out.triangles.push_back(remap[i]);
  return out;
}

void Append(const Mesh& piece, Mesh* all) {
  const uint32_t base = static_cast<uint32_t>(all->vertex_count());
  all->positions.insert(all->positions.end(), piece.positions.begin(), piece.positions.end());
  for (uint32_t i : piece.triangles) all->triangles.push_back(base + i);
}

class DistributedQueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto source = MakeProceduralSource(ProceduralSpec{.kind = "rmi", .dims = {50, 46, 54}, .timestep = 150});
    ASSERT_TRUE(source.ok()) << source.status().message();
    source_ = std::move(*source);
    ASSERT_TRUE(index::IngestTimeStep(fs_.get(), "/plain", 0, source_.get(), options_, nullptr).ok());
  }

  // The store for p ranks: the plain store for p = 1, else a partitioned one.
  std::string Store(int p) {
    if (p == 1) return "/plain";
    const std::string dir = "/p" + std::to_string(p);
    auto r = index::IngestPartitionedTimeStep(fs_.get(), dir, 0, source_.get(), options_, {.partitions = p}, nullptr);
    EXPECT_TRUE(r.ok()) << r.status().message();
    return dir;
  }

  // This rank's share of step 0 of `store`.
  Result<RankStep> OpenRank(Communicator& comm, const std::string& store) {
    VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<voxstore::Store> opened, voxstore::Store::Open(store, fs_.get()));
    return OpenRankStep(comm, *opened, 0);
  }

  Mesh SingleProcess(double iso, QueryStats* stats) {
    auto catalog = Catalog::Open(fs_.get(), "/plain");
    EXPECT_TRUE(catalog.ok());
    auto step = index::OpenTimeStep(fs_.get(), *catalog, 0);
    EXPECT_TRUE(step.ok());
    MemoryMeshSink sink;
    EXPECT_TRUE(RunIsosurfaceQuery(*step, iso, {}, &sink, stats).ok());
    return sink.TakeMesh();
  }

  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::unique_ptr<VolumeSource> source_;
  IngestOptions options_;
};

TEST_F(DistributedQueryTest, UnionOfPiecesEqualsSingleProcessMesh) {
  for (int p = 1; p <= 4; ++p) {
    const std::string store = Store(p);
    for (double iso : {60.0, 128.0, 200.0}) {
      SCOPED_TRACE("p=" + std::to_string(p) + " iso=" + std::to_string(iso));
      QueryStats single;
      const Mesh expected = SingleProcess(iso, &single);
      ASSERT_GT(expected.triangle_count(), 0u);
      std::vector<Mesh> pieces(p);
      DistributedQueryResult root;
      const auto statuses = RunRanks(p, [&](Communicator& comm) -> Status {
        VOXSTORE_ASSIGN_OR_RETURN(RankStep step, OpenRank(comm, store));
        MemoryMeshSink sink;
        DistributedQueryResult result;
        VOXSTORE_RETURN_IF_ERROR(RunDistributedQuery(comm, *step.partition, iso, {}, &sink, &result));
        pieces[comm.rank()] = sink.TakeMesh();
        if (comm.rank() == 0) root = result;
        return Status::Ok();
      });
      for (const Status& s : statuses) ASSERT_TRUE(s.ok()) << s.message();
      Mesh all;
      for (const Mesh& piece : pieces) Append(piece, &all);
      EXPECT_TRUE(testing::SameMesh(Weld(expected), Weld(all)));
      ASSERT_EQ(root.ranks.size(), static_cast<size_t>(p));
      EXPECT_EQ(root.total.active_metacells, single.active_metacells);
      EXPECT_EQ(root.total.triangles, single.triangles);
      for (int r = 0; r < p; ++r) EXPECT_EQ(root.ranks[r].triangles, pieces[r].triangle_count());
      EXPECT_EQ(root.balance.metacells, Catalog::Open(fs_.get(), "/plain")->Find(0)->stats.metacells);
      EXPECT_DOUBLE_EQ(root.balance.bound, index::BalanceBound(root.balance.metacells, p));
      EXPECT_LE(static_cast<double>(root.balance.max_minus_min()), root.balance.bound);
    }
  }
}

TEST_F(DistributedQueryTest, GatheredPlyEqualsSingleProcessMesh) {
  for (int p = 1; p <= 4; ++p) {
    SCOPED_TRACE("p=" + std::to_string(p));
    const std::string store = Store(p);
    QueryStats single;
    const Mesh expected = SingleProcess(128, &single);
    ASSERT_TRUE(fs_->CreateDirs("/out").ok());
    const auto statuses = RunRanks(p, [&](Communicator& comm) -> Status {
      VOXSTORE_ASSIGN_OR_RETURN(RankStep step, OpenRank(comm, store));
      const std::string piece = "/out/piece." + std::to_string(comm.rank()) + ".ply";
      VOXSTORE_ASSIGN_OR_RETURN(auto writer, PlyWriter::ToFile(fs_.get(), piece, false));
      DistributedQueryResult result;
      VOXSTORE_RETURN_IF_ERROR(RunDistributedQuery(comm, *step.partition, 128, {}, writer.get(), &result));
      std::unique_ptr<PlyWriter> gathered;
      if (comm.rank() == 0) {
        VOXSTORE_ASSIGN_OR_RETURN(gathered, PlyWriter::ToFile(fs_.get(), "/out/mesh.ply", false));
      }
      // Small chunks: many rounds of pulls.
      return GatherPieces(comm, fs_.get(), piece, gathered.get(), 1000);
    });
    for (const Status& s : statuses) ASSERT_TRUE(s.ok()) << s.message();
    auto mesh = ReadPly(fs_.get(), "/out/mesh.ply");
    ASSERT_TRUE(mesh.ok()) << mesh.status().message();
    EXPECT_EQ(mesh->triangle_count(), expected.triangle_count());
    EXPECT_TRUE(testing::SameMesh(Weld(expected), Weld(*mesh)));
  }
}

TEST_F(DistributedQueryTest, RankCountOtherThanPartitionsFailsOnEveryRank) {
  const std::string store = Store(3);
  const auto statuses = RunRanks(2, [&](Communicator& comm) {
    return OpenRank(comm, store).status();
  });
  for (const Status& s : statuses) {
    EXPECT_EQ(s.message(), "rank 0: store /p3 has 3 partition(s); run 3 rank(s), not 2");
  }
}

TEST_F(DistributedQueryTest, MissingPartitionFailsOnEveryRank) {
  const std::string store = Store(3);
  ASSERT_TRUE(fs_->RemoveFile("/p3/part-001/catalog.json").ok());
  const auto statuses = RunRanks(3, [&](Communicator& comm) {
    return OpenRank(comm, store).status();
  });
  for (const Status& s : statuses) {
    EXPECT_EQ(s.message(), "rank 1: store /p3: partition 1 (/p3/part-001): /p3/part-001: not a voxstore store (no catalog.json)");
  }
}

TEST_F(DistributedQueryTest, CorruptPartitionFailsOnEveryRankAndPublishesNoPiece) {
  const std::string store = Store(2);
  auto part = Catalog::Open(fs_.get(), "/p2/part-001");
  ASSERT_TRUE(part.ok());
  const std::string bricks = JoinPath(part->StepPath(*part->Find(0)), index::kBricksFileName);
  auto bytes = ReadFileToString(fs_.get(), bricks);
  ASSERT_TRUE(bytes.ok());
  std::string damaged = *bytes;
  for (size_t i = 64; i < damaged.size() / 2; i += 97) damaged[i] ^= 0x5a;  // inside the chunks
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), bricks, damaged).ok());
  ASSERT_TRUE(fs_->CreateDirs("/out").ok());
  const auto statuses = RunRanks(2, [&](Communicator& comm) -> Status {
    VOXSTORE_ASSIGN_OR_RETURN(RankStep step, OpenRank(comm, store));
    const std::string piece = "/out/c." + std::to_string(comm.rank()) + ".ply";
    VOXSTORE_ASSIGN_OR_RETURN(auto writer, PlyWriter::ToFile(fs_.get(), piece, false));
    DistributedQueryResult result;
    Status s = RunDistributedQuery(comm, *step.partition, 128, {}, writer.get(), &result);
    if (!s.ok()) (void)fs_->RemoveFile(piece);  // what the tool does with a published piece
    return s;
  });
  ASSERT_FALSE(statuses[0].ok());
  EXPECT_EQ(statuses[0].message().rfind("rank 1: ", 0), 0u) << statuses[0].message();
  EXPECT_EQ(statuses[1].message(), statuses[0].message());
  EXPECT_FALSE(fs_->FileExists("/out/c.0.ply"));
  EXPECT_FALSE(fs_->FileExists("/out/c.1.ply"));
}

TEST_F(DistributedQueryTest, GatherOfAMissingPieceFailsOnEveryRank) {
  const std::string store = Store(2);
  ASSERT_TRUE(fs_->CreateDirs("/out").ok());
  const auto statuses = RunRanks(2, [&](Communicator& comm) -> Status {
    std::unique_ptr<PlyWriter> gathered;
    if (comm.rank() == 0) {
      VOXSTORE_ASSIGN_OR_RETURN(gathered, PlyWriter::ToFile(fs_.get(), "/out/none.ply", false));
    }
    return GatherPieces(comm, fs_.get(), "/out/absent." + std::to_string(comm.rank()) + ".ply", gathered.get());
  });
  ASSERT_FALSE(statuses[0].ok());
  EXPECT_EQ(statuses[0].message(), statuses[1].message());
  EXPECT_FALSE(fs_->FileExists("/out/none.ply"));
}

}  // namespace
}  // namespace voxstore::query
