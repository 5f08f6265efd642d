// The query engine end to end: volume → store → (t, λ) query, against the brute-force marching
// cubes over the whole volume.
#include "query/isosurface_query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "index/step/time_step_ingest.h"
#include "query/ply_reader.h"
#include "query/ply_writer.h"
#include "storage/base/checksum.h"
#include "storage/base/endian.h"
#include "storage/store/blob_file.h"
#include "storage/testing_file_system.h"
#include "tests/query/mesh_checks.h"
#include "tests/query/reference_marching_cubes.h"
#include "tests/query/test_volumes.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::query {
namespace {

using testing::Volume;

template <typename T>
voxstore::testing::MemoryVolumeSource SourceOf(const Volume<T>& v) {
  return voxstore::testing::MemoryVolumeSource::FromSamples(VolumeInfo{v.dims, ScalarTypeOf<T>::value}, v.values);
}

template <typename T>
index::TimeStep IngestAndOpen(FileSystem* fs, const Volume<T>& volume, const IngestOptions& options) {
  auto source = SourceOf(volume);
  auto ingested = index::IngestTimeStep(fs, "/store", 0, &source, options, nullptr);
  EXPECT_TRUE(ingested.ok()) << ingested.status().message();
  auto catalog = Catalog::Open(fs, "/store");
  EXPECT_TRUE(catalog.ok());
  auto step = index::OpenTimeStep(fs, *catalog, 0);
  EXPECT_TRUE(step.ok()) << step.status().message();
  return std::move(*step);
}

Result<Mesh> Query(const index::TimeStep& step, double iso, QueryStats* stats, int threads = 0) {
  MemoryMeshSink sink;
  QueryOptions options;
  options.threads = threads;
  options.batch_bytes = 8 << 10;  // several batches even on small volumes
  options.queue_batches = 2;
  VOXSTORE_RETURN_IF_ERROR(RunIsosurfaceQuery(step, iso, options, &sink, stats));
  EXPECT_TRUE(sink.finished());
  return sink.TakeMesh();
}

template <typename T>
void ExpectStoreMatchesBruteForce(Dims dims, double lo, double step_value, int levels, int m, Compression compression) {
  auto fs = NewMemoryFileSystem();
  const Volume<T> volume = testing::RandomVolume<T>(dims, 11, lo, step_value, levels);
  IngestOptions options;
  options.metacell_size = m;
  options.compression = compression;
  const index::TimeStep step = IngestAndOpen(fs.get(), volume, options);
  for (int i = 0; i < levels; ++i) {
    // Values equal to data values, and halfway between them.
    for (double iso : {lo + i * step_value, lo + (i + 0.5) * step_value}) {
      QueryStats stats;
      auto mesh = Query(step, iso, &stats);
      ASSERT_TRUE(mesh.ok()) << mesh.status().message();
      const Mesh expected = testing::ReferenceMarchingCubes(volume, iso);
      EXPECT_TRUE(testing::SameMesh(expected, *mesh)) << "iso " << iso << " m " << m;
      EXPECT_EQ(stats.triangles, expected.triangle_count());
      if (compression == Compression::kNone) {
        EXPECT_GE(stats.bytes_read, stats.active_bytes);
      }
    }
  }
}

TEST(IsosurfaceQueryTest, StoreMeshEqualsBruteForceForEveryType) {
  ExpectStoreMatchesBruteForce<uint8_t>({23, 17, 29}, 0, 40, 6, 8, Compression::kNone);
  ExpectStoreMatchesBruteForce<uint16_t>({19, 31, 13}, 100, 700, 5, 4, Compression::kZstd);
  ExpectStoreMatchesBruteForce<int16_t>({17, 9, 26}, -900, 450, 5, 8, Compression::kNone);
  ExpectStoreMatchesBruteForce<float>({21, 21, 21}, -1.0f, 0.5f, 5, 16, Compression::kZstd);
}

TEST(IsosurfaceQueryTest, OneCellThickGridsAndConstantVolumes) {
  ExpectStoreMatchesBruteForce<uint8_t>({2, 19, 23}, 0, 50, 4, 8, Compression::kNone);
  ExpectStoreMatchesBruteForce<uint8_t>({17, 2, 2}, 0, 50, 4, 4, Compression::kNone);
  auto fs = NewMemoryFileSystem();
  Volume<uint8_t> constant{{12, 12, 12}, std::vector<uint8_t>(12 * 12 * 12, 7)};
  const index::TimeStep step = IngestAndOpen(fs.get(), constant, {});
  QueryStats stats;
  auto mesh = Query(step, 7, &stats);
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->triangle_count(), 0u);
  EXPECT_EQ(stats.bytes_read, 0u);
}

TEST(IsosurfaceQueryTest, SphereFromTheStoreIsAWatertightManifoldWithTheRightArea) {
  auto fs = NewMemoryFileSystem();
  const double r = 21.3;
  const Volume<float> sphere = testing::SphereVolume({51, 49, 53}, {25.2, 24.1, 26.3}, r);
  const index::TimeStep step = IngestAndOpen(fs.get(), sphere, {});
  QueryStats stats;
  auto mesh = Query(step, 0.0, &stats);
  ASSERT_TRUE(mesh.ok());
  EXPECT_TRUE(testing::IsClosedOrientedManifold(*mesh));
  EXPECT_EQ(testing::EulerCharacteristic(*mesh), 2);
  EXPECT_NEAR(testing::SurfaceArea(*mesh), 4 * M_PI * r * r, 0.01 * 4 * M_PI * r * r);
}

TEST(IsosurfaceQueryTest, SameMeshForAnyThreadCountAndConcurrentQueries) {
  auto fs = NewMemoryFileSystem();
  const Volume<uint16_t> volume = testing::RandomVolume<uint16_t>({33, 29, 31}, 5, 0, 1000, 6);
  const index::TimeStep step = IngestAndOpen(fs.get(), volume, {});
  QueryStats stats;
  auto one = Query(step, 2500, &stats, 1);
  ASSERT_TRUE(one.ok());
  std::vector<std::thread> threads;
  std::vector<Result<Mesh>> results(4, Status::Cancelled("not run"));
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      QueryStats s;
      results[i] = Query(step, 2500, &s, 2);
    });
  }
  for (auto& t : threads) t.join();
  for (auto& r : results) {
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(testing::SameMesh(*one, *r));
  }
}

TEST(IsosurfaceQueryTest, RejectsIsovaluesOutsideTheType) {
  EXPECT_FALSE(ValidateIsovalue(256, ScalarType::kUint8).ok());
  EXPECT_FALSE(ValidateIsovalue(-1, ScalarType::kUint16).ok());
  EXPECT_FALSE(ValidateIsovalue(std::nan(""), ScalarType::kFloat32).ok());
  EXPECT_TRUE(ValidateIsovalue(-32768, ScalarType::kInt16).ok());
  EXPECT_NE(ValidateIsovalue(300, ScalarType::kUint8).message().find("uint8"), std::string::npos);
}

// A bit flipped in a chunk is reported with the file and chunk; the PLY is not published.
TEST(IsosurfaceQueryTest, CorruptChunkFailsTheQueryAndLeavesNoMesh) {
  auto base = NewMemoryFileSystem();
  const Volume<uint8_t> volume = testing::RandomVolume<uint8_t>({40, 40, 40}, 9, 0, 40, 6);
  {
    auto source = SourceOf(volume);
    ASSERT_TRUE(index::IngestTimeStep(base.get(), "/store", 0, &source, {}, nullptr).ok());
  }
  FaultInjectingFileSystem fs(base.get());
  auto catalog = Catalog::Open(&fs, "/store");
  ASSERT_TRUE(catalog.ok());
  const std::string bricks = JoinPath(catalog->StepPath(*catalog->Find(0)), index::kBricksFileName);
  fs.FlipBit(bricks, 5000, 3);  // inside the first chunk's records
  auto step = index::OpenTimeStep(&fs, *catalog, 0);
  ASSERT_TRUE(step.ok());
  ASSERT_TRUE(fs.CreateDirs("/out").ok());
  auto writer = PlyWriter::ToFile(&fs, "/out/mesh.ply", false);
  ASSERT_TRUE(writer.ok());
  QueryStats stats;
  Status s = RunIsosurfaceQuery(*step, 1, {}, writer->get(), &stats);  // λ = 1: every stored metacell
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("bricks"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("chunk"), std::string::npos) << s.message();
  writer->reset();
  EXPECT_FALSE(fs.FileExists("/out/mesh.ply"));
  auto names = fs.ListDir("/out");
  ASSERT_TRUE(names.ok());
  EXPECT_TRUE(names->empty());
}

// A store whose index predates the chunk summary (format version 1) reads its prefixes chunk by
// chunk as before and answers with the same mesh, in as many requests or more.
TEST(IsosurfaceQueryTest, AnIndexWithoutChunkSummaryGivesTheSameMeshes) {
  auto fs = NewMemoryFileSystem();
  const Volume<uint8_t> volume = testing::RandomVolume<uint8_t>({45, 41, 43}, 4, 0, 40, 6);
  index::TimeStep step = IngestAndOpen(fs.get(), volume, {});
  ASSERT_NE(step.tree.records_per_chunk(), 0u);
  auto catalog = Catalog::Open(fs.get(), "/store");
  ASSERT_TRUE(catalog.ok());
  const std::string index_path = JoinPath(catalog->StepPath(*catalog->Find(0)), index::kIndexFileName);
  // Version 1 bytes: no records-per-chunk field after the 32-byte header, no summary at the end.
  auto bytes = ReadBlobFile(fs.get(), index_path, index::kIndexBlobKind);
  ASSERT_TRUE(bytes.ok());
  const size_t summary = step.tree.boundary_vmins().size();  // one byte per uint8 value
  std::string v1 = bytes->substr(0, 32) + bytes->substr(36, bytes->size() - 36 - summary - 8);
  v1[4] = 1;
  char seal[8];
  StoreLE<uint64_t>(seal, Checksum64(v1.data(), v1.size()));
  v1.append(seal, 8);
  ASSERT_TRUE(fs->RemoveFile(index_path).ok());
  ASSERT_TRUE(WriteBlobFile(fs.get(), index_path, index::kIndexBlobKind, v1).ok());
  auto old = index::OpenTimeStep(fs.get(), *catalog, 0);
  ASSERT_TRUE(old.ok()) << old.status().message();
  EXPECT_EQ(old->tree.records_per_chunk(), 0u);
  for (double iso : {1.0, 20.0, 60.0, 100.0, 180.0}) {
    QueryStats with_summary, without;
    auto a = Query(step, iso, &with_summary);
    auto b = Query(*old, iso, &without);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(testing::SameMesh(*a, *b)) << "iso " << iso;
    EXPECT_TRUE(testing::SameMesh(testing::ReferenceMarchingCubes(volume, iso), *a)) << "iso " << iso;
    EXPECT_EQ(with_summary.active_metacells, without.active_metacells);
    EXPECT_LE(with_summary.requests, without.requests) << "iso " << iso;
  }
}

}  // namespace
}  // namespace voxstore::query
