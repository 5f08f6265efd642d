// QueryIsosurface (voxstore/query.h) on a Store's Step against the brute-force marching cubes of the
// whole volume: plain and partitioned stores, several isovalues, per-call statistics when queries
// run at once on one Step, the query's own budget, and the isovalue check.
#include "voxstore/query.h"

#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "tests/query/reference_marching_cubes.h"
#include "tests/query/test_volumes.h"
#include "tests/support/memory_volume_source.h"
#include "voxstore/store.h"

namespace voxstore::query::testing {
namespace {

constexpr double kIsos[] = {2.5, 4.0, 5.5};

class StoreQueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    volume_ = RandomVolume<uint8_t>({29, 35, 31}, 7, 0, 1, 8);
    std::vector<char> bytes(volume_.values.size());
    std::memcpy(bytes.data(), volume_.values.data(), bytes.size());
    source_ = std::make_unique<voxstore::testing::MemoryVolumeSource>(VolumeInfo{volume_.dims, ScalarType::kUint8},
                                                                      std::move(bytes));
  }

  // Step 0 of a fresh store of `partitions` partitions holding the volume.
  std::shared_ptr<const Step> OpenStep(int partitions) {
    const std::string dir = partitions == 1 ? "plain" : "partitioned";
    auto store = Store::Create(dir, fs_.get());
    EXPECT_TRUE(store.ok());
    IngestOptions options;
    options.partitions = partitions;
    EXPECT_TRUE((*store)->Ingest(0, source_.get(), options).ok());
    auto step = (*store)->OpenStep(0);
    EXPECT_TRUE(step.ok()) << step.status().message();
    return *step;
  }

  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  Volume<uint8_t> volume_;
  std::unique_ptr<voxstore::testing::MemoryVolumeSource> source_;
};

TEST_F(StoreQueryTest, APlainStoreGivesTheMeshOfTheWholeVolume) {
  const std::shared_ptr<const Step> step = OpenStep(1);
  for (double iso : kIsos) {
    SCOPED_TRACE(iso);
    const Mesh expected = ReferenceMarchingCubes(volume_, iso);
    MemoryMeshSink sink;
    QueryStats stats;
    ASSERT_TRUE(QueryIsosurface(*step, iso, {}, &sink, &stats).ok());
    EXPECT_TRUE(sink.finished());
    EXPECT_EQ(sink.mesh().triangle_count(), expected.triangle_count());
    EXPECT_EQ(sink.mesh().vertex_count(), expected.vertex_count());
    EXPECT_EQ(stats.triangles, expected.triangle_count());
    EXPECT_EQ(stats.active_cells, CountActiveCells(volume_, iso));
  }
}

TEST_F(StoreQueryTest, APartitionedStoreGivesEveryTriangleOnceInOneValidMesh) {
  const std::shared_ptr<const Step> step = OpenStep(3);
  for (double iso : kIsos) {
    SCOPED_TRACE(iso);
    const Mesh expected = ReferenceMarchingCubes(volume_, iso);
    MemoryMeshSink sink;  // checks that every triangle names a vertex appended before it
    QueryStats stats;
    ASSERT_TRUE(QueryIsosurface(*step, iso, {}, &sink, &stats).ok());
    EXPECT_TRUE(sink.finished());
    EXPECT_EQ(sink.mesh().triangle_count(), expected.triangle_count());
    // Vertices on faces between two partitions' metacells come once per partition.
    EXPECT_GE(sink.mesh().vertex_count(), expected.vertex_count());
    EXPECT_EQ(stats.vertices, sink.mesh().vertex_count());
    EXPECT_EQ(stats.active_cells, CountActiveCells(volume_, iso));
  }
}

TEST_F(StoreQueryTest, QueriesRunningAtOnceOnOneStepEachGetTheirOwnAnswer) {
  const std::shared_ptr<const Step> step = OpenStep(1);
  std::vector<QueryStats> alone(std::size(kIsos));
  for (size_t i = 0; i < alone.size(); ++i) {
    CountingMeshSink sink;
    ASSERT_TRUE(QueryIsosurface(*step, kIsos[i], {}, &sink, &alone[i]).ok());
  }
  std::vector<QueryStats> together(std::size(kIsos));
  std::vector<Status> statuses(std::size(kIsos));
  std::vector<std::thread> threads;
  for (size_t i = 0; i < together.size(); ++i) {
    threads.emplace_back([&, i] {
      CountingMeshSink sink;
      statuses[i] = QueryIsosurface(*step, kIsos[i], QueryOptions{.threads = 1}, &sink, &together[i]);
    });
  }
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < together.size(); ++i) {
    ASSERT_TRUE(statuses[i].ok()) << statuses[i].message();
    EXPECT_EQ(together[i].triangles, alone[i].triangles);
    EXPECT_EQ(together[i].active_metacells, alone[i].active_metacells);
    // Each query counts its own reads, not those of the others on the same brick file.
    EXPECT_GT(alone[i].bytes_read, 0u);
    EXPECT_EQ(together[i].bytes_read, alone[i].bytes_read);
    EXPECT_EQ(together[i].requests, alone[i].requests);
  }
}

TEST_F(StoreQueryTest, AQueryDividesItsOwnBudgetAndRefusesOneTooSmall) {
  const std::shared_ptr<const Step> step = OpenStep(1);
  CountingMeshSink tight_sink, roomy_sink;
  QueryStats tight, roomy;
  // 128 MiB leaves the batches 1.3 MiB of the 4 MiB they may hold: the same mesh, in more batches.
  ASSERT_TRUE(QueryIsosurface(*step, kIsos[1], {.memory_budget = uint64_t{128} << 20}, &tight_sink, &tight).ok());
  ASSERT_TRUE(QueryIsosurface(*step, kIsos[1], {}, &roomy_sink, &roomy).ok());
  EXPECT_EQ(tight.triangles, roomy.triangles);
  EXPECT_EQ(tight.vertices, roomy.vertices);
  const Status s = QueryIsosurface(*step, kIsos[1], {.memory_budget = uint64_t{64} << 20}, &tight_sink);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(), "memory budget 64 MiB: the brick reader's buffers alone take 96 MiB; give at least 128 MiB");
}

TEST_F(StoreQueryTest, AnIsovalueOutsideTheSampleTypeIsRefusedInOneLine) {
  const std::shared_ptr<const Step> step = OpenStep(1);
  CountingMeshSink sink;
  const Status s = QueryIsosurface(*step, 300, {}, &sink);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(), "isovalue 300: outside the range of uint8 (0..255)");
  EXPECT_FALSE(sink.finished());
}

}  // namespace
}  // namespace voxstore::query::testing
