// The metacell triangulation (through ExtractIsosurface, all stages) against the brute-force
// oracle on random volumes of every sample type.
#include "query/metacell_triangulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "query/isosurface.h"
#include "voxstore/query.h"
#include "tests/query/mesh_checks.h"
#include "tests/query/reference_marching_cubes.h"
#include "tests/query/test_volumes.h"

namespace voxstore::query {
namespace {

using testing::EncodeRecords;
using testing::RandomVolume;
using testing::Records;
using testing::ReferenceMarchingCubes;
using testing::SameMesh;
using testing::Volume;

// Odd sizes: one-cell-thick grids, partial metacells, a single cell.
const std::vector<Dims> kDims = {{2, 2, 2},    {2, 7, 3},   {9, 2, 13}, {17, 11, 5},
                                 {13, 13, 13}, {33, 9, 17}, {5, 18, 2}};

template <typename T>
Mesh Extract(const Records& records, Dims dims, int m, double iso, IsosurfaceOptions options,
             IsosurfaceStats* stats = nullptr) {
  MemoryMeshSink sink;
  const Status s = ExtractIsosurface<T>(records.bytes.data(), records.count, MetacellGrid(dims, m), iso,
                                        options, &sink, stats);
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(sink.finished());
  return sink.TakeMesh();
}

// levels values lo, lo + step, ...; isovalues that hit data values, lie between them and outside.
template <typename T>
void CheckAgainstReference(double lo, double step, int levels, const std::vector<double>& isos,
                           const std::vector<int>& metacell_sizes = {4, 8}) {
  uint32_t seed = 1;
  for (const Dims& dims : kDims) {
    const Volume<T> volume = RandomVolume<T>(dims, seed++, lo, step, levels);
    for (int m : metacell_sizes) {
      const Records records = EncodeRecords(volume, m);
      for (double iso : isos) {
        SCOPED_TRACE("dims " + DimsToString(dims) + " m " + std::to_string(m) + " iso " +
                     std::to_string(iso));
        IsosurfaceOptions options;
        options.threads = 3;
        options.records_per_batch = 2;  // many batches: vertices shared across batches
        IsosurfaceStats stats;
        const Mesh mesh = Extract<T>(records, dims, m, iso, options, &stats);
        const Mesh expected = ReferenceMarchingCubes(volume, iso);
        EXPECT_TRUE(SameMesh(expected, mesh));
        EXPECT_EQ(stats.active_cells, testing::CountActiveCells(volume, iso));
        EXPECT_EQ(stats.triangles, mesh.triangle_count());
        EXPECT_EQ(stats.vertices, mesh.vertex_count());
        EXPECT_EQ(stats.metacells, static_cast<int64_t>(records.count));
      }
    }
  }
}

TEST(MetacellTriangulatorTest, Uint8MatchesBruteForceIncludingIsoEqualToData) {
  CheckAgainstReference<uint8_t>(0, 1, 6, {0, 1, 2, 3, 5, 2.5, 6, 255});
}

TEST(MetacellTriangulatorTest, Uint16MatchesBruteForce) {
  CheckAgainstReference<uint16_t>(1000, 250, 5, {1000, 1250, 1500, 1333.3, 2000});
}

TEST(MetacellTriangulatorTest, Int16MatchesBruteForce) {
  CheckAgainstReference<int16_t>(-300, 100, 7, {-300, -100, 0, 50.5, 300});
}

// The inside masks of vertex rows are built many samples at a time for 8- and 16-bit types:
// values and isovalues at the ends of each type's range, and 17-vertex rows (m = 16).
TEST(MetacellTriangulatorTest, RowMasksHoldAtTheEndsOfEveryTypeRangeAndForEveryMetacellSize) {
  CheckAgainstReference<uint8_t>(250, 1, 6, {250, 252.5, 255}, {4, 8, 16});
  CheckAgainstReference<uint8_t>(0, 1, 3, {0, 1, 1.5}, {16});
  CheckAgainstReference<uint16_t>(32766, 1, 4, {32767, 32768, 32768.5}, {8, 16});
  CheckAgainstReference<uint16_t>(65532, 1, 4, {65532, 65535}, {16});
  CheckAgainstReference<uint16_t>(0, 1, 3, {0, 1, 2}, {16});
  CheckAgainstReference<int16_t>(-32768, 16384, 4, {-32768, -1, 0, 16384}, {8, 16});
  CheckAgainstReference<int16_t>(32764, 1, 4, {32765.5, 32767}, {16});
  CheckAgainstReference<float>(-1, 0.5, 5, {-1, 0.25, 1}, {16});
}

TEST(MetacellTriangulatorTest, FloatMatchesBruteForce) {
  CheckAgainstReference<float>(-1, 0.25, 9, {-1, 0, 0.25, 0.1, 1});
}

TEST(MetacellTriangulatorTest, ActiveRecordsInAnyOrderGiveTheSameMesh) {
  const Dims dims = {29, 26, 27};
  const Volume<float> volume = testing::SphereVolume(dims, {12.5, 14.2, 11.9}, 7);
  for (int m : {4, 8}) {
    const Records all = EncodeRecords(volume, m);
    Records active = testing::ActiveRecords<float>(all, 0);
    ASSERT_GT(active.count, 0u);
    ASSERT_LT(active.count, all.count);
    std::vector<size_t> order(active.count);
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), std::mt19937(3));
    Records shuffled = active;
    for (size_t i = 0; i < order.size(); ++i) {
      std::copy_n(active.record(order[i]), active.record_bytes,
                  shuffled.bytes.data() + i * active.record_bytes);
    }
    IsosurfaceOptions options;
    options.records_per_batch = 3;
    EXPECT_TRUE(
        SameMesh(Extract<float>(all, dims, m, 0, options), Extract<float>(shuffled, dims, m, 0, options)));
  }
}

TEST(MetacellTriangulatorTest, OutputDoesNotDependOnThreadCount) {
  const Dims dims = {30, 25, 20};
  const Volume<int16_t> volume = RandomVolume<int16_t>(dims, 11, -2, 1, 5);
  const Records records = EncodeRecords(volume, 4);
  IsosurfaceOptions one;
  one.threads = 1;
  one.records_per_batch = 5;
  one.normals = true;
  IsosurfaceOptions many = one;
  many.threads = 4;
  const Mesh a = Extract<int16_t>(records, dims, 4, 0.5, one),
             b = Extract<int16_t>(records, dims, 4, 0.5, many);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(MetacellTriangulatorTest, MarksVerticesOnPlanesBetweenMetacellsAsShared) {
  const Dims dims = {17, 9, 9};  // two metacells of size 8 along x, meeting at x = 8
  const Volume<uint8_t> volume = RandomVolume<uint8_t>(dims, 5, 0, 1, 2);
  const Records records = EncodeRecords(volume, 8);
  ASSERT_EQ(records.count, 2u);
  MetacellTriangulator<uint8_t> triangulator(MetacellGrid(dims, 8), 0.5,
                                             false);  // vertices at edge midpoints
  ASSERT_TRUE(triangulator.Add(records.record(0)).ok());
  const BatchMesh batch = triangulator.TakeBatch();
  ASSERT_FALSE(batch.shared.empty());
  std::vector<bool> is_shared(batch.vertex_count());
  std::set<uint64_t> edges;
  for (const BatchMesh::SharedVertex& shared : batch.shared) {
    EXPECT_TRUE(edges.insert(shared.edge).second) << "edge " << shared.edge << " listed twice";
    is_shared[shared.vertex] = true;
    EXPECT_EQ(batch.positions[3 * shared.vertex], 8.0f);
    EXPECT_EQ(shared.sharers, 2);
    EXPECT_NE(shared.edge % 3, 0u);  // y or z edges lie in the plane x = 8
  }
  for (size_t v = 0; v < batch.vertex_count(); ++v) {
    if (!is_shared[v]) {
      EXPECT_LT(batch.positions[3 * v], 8.0f);
    }
  }
}

TEST(MetacellTriangulatorTest, RejectsARecordIdOutsideTheGrid) {
  const Dims dims = {9, 9, 9};
  Records records = EncodeRecords(RandomVolume<uint8_t>(dims, 5, 0, 1, 2), 8);
  records.bytes[0] = 7;  // id 7 in a grid of one metacell
  MetacellTriangulator<uint8_t> triangulator(MetacellGrid(dims, 8), 1, false);
  const Status s = triangulator.Add(records.record(0));
  EXPECT_EQ(s.code(), Status::Code::kCorruption);
  EXPECT_EQ(s.message(), "metacell record id 7: expected an id below 1");
}

}  // namespace
}  // namespace voxstore::query
