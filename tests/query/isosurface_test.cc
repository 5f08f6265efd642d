#include "query/isosurface.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "voxstore/query.h"
#include "tests/query/mesh_checks.h"
#include "tests/query/reference_marching_cubes.h"
#include "tests/query/test_volumes.h"

namespace voxstore::query {
namespace {

using testing::EncodeRecords;
using testing::Records;
using testing::SphereVolume;
using testing::Volume;

constexpr std::array<double, 3> kCenter = {31.3, 32.6, 30.8};

Mesh ExtractSphere(double radius, int m, bool normals, Dims dims = {64, 66, 63}) {
  const Volume<float> volume = SphereVolume(dims, kCenter, radius);
  const Records records = EncodeRecords(volume, m);
  IsosurfaceOptions options;
  options.normals = normals;
  MemoryMeshSink sink;
  const Status s = ExtractIsosurface<float>(records.bytes.data(), records.count, MetacellGrid(dims, m), 0.0, options,
                                            &sink, nullptr);
  EXPECT_TRUE(s.ok()) << s.message();
  return sink.TakeMesh();
}

TEST(IsosurfaceTest, SphereIsAWatertightManifoldWithTheRightArea) {
  for (int m : {4, 8}) {
    for (double radius : {20.0, 27.5}) {
      SCOPED_TRACE("m " + std::to_string(m) + " radius " + std::to_string(radius));
      const Mesh mesh = ExtractSphere(radius, m, false);
      EXPECT_TRUE(testing::IsClosedOrientedManifold(mesh));
      EXPECT_EQ(testing::EulerCharacteristic(mesh), 2);
      const double area = 4 * std::numbers::pi * radius * radius;
      EXPECT_NEAR(testing::SurfaceArea(mesh), area, 0.01 * area);
    }
  }
}

TEST(IsosurfaceTest, TrianglesAndNormalsFaceLowerValues) {
  // Values fall outwards from the centre, so both point outwards.
  const Mesh mesh = ExtractSphere(20, 8, true);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    double radial[3], length = 0;
    for (int a = 0; a < 3; ++a) {
      radial[a] = mesh.positions[3 * v + a] - kCenter[a];
      length += radial[a] * radial[a];
    }
    double dot = 0;
    for (int a = 0; a < 3; ++a) dot += mesh.normals[3 * v + a] * radial[a] / std::sqrt(length);
    EXPECT_GT(dot, 0.99) << "vertex " << v;
  }
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const float* p[3];
    for (int k = 0; k < 3; ++k) p[k] = &mesh.positions[3 * mesh.triangles[3 * t + k]];
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double w[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    double outward = 0;
    for (int a = 0; a < 3; ++a) outward += n[a] * (p[0][a] - kCenter[a]);
    EXPECT_GT(outward, 0) << "triangle " << t;
  }
}

TEST(IsosurfaceTest, SeveralAddCallsShareVerticesAndEmptyTheFaceMap) {
  const Dims dims = {40, 37, 35};
  const Volume<float> volume = SphereVolume(dims, {19.5, 18.2, 17.1}, 14);
  const MetacellGrid grid(dims, 4);
  const Records records = testing::ActiveRecords<float>(EncodeRecords(volume, 4), 0.0);
  MemoryMeshSink sink;
  IsosurfaceOptions options;
  options.records_per_batch = 4;
  IsosurfaceExtractor<float> extractor(grid, 0.0, options, &sink);
  const size_t half = records.count / 2;
  ASSERT_TRUE(extractor.Add(records.record(0), half).ok());
  EXPECT_GT(extractor.open_shared_vertices(), 0u);
  ASSERT_TRUE(extractor.Add(records.record(half), records.count - half).ok());
  EXPECT_EQ(extractor.open_shared_vertices(), 0u);
  ASSERT_TRUE(extractor.Finish().ok());
  EXPECT_TRUE(sink.finished());
  EXPECT_TRUE(testing::SameMesh(testing::ReferenceMarchingCubes(volume, 0.0), sink.mesh()));
  EXPECT_TRUE(testing::IsClosedOrientedManifold(sink.mesh()));
  EXPECT_EQ(extractor.stats().metacells, static_cast<int64_t>(records.count));
  EXPECT_EQ(extractor.stats().vertices, sink.mesh().vertex_count());
  EXPECT_GE(extractor.stats().seconds, extractor.stats().output_seconds);
}

TEST(IsosurfaceTest, AnAddOfSeveralSpansEqualsTheBruteForceMeshForAnyThreadCount) {
  const Dims dims = {40, 37, 35};
  const Volume<float> volume = SphereVolume(dims, {19.5, 18.2, 17.1}, 14);
  const MetacellGrid grid(dims, 4);
  const Records records = EncodeRecords(volume, 4);
  // Spans of 1, 2, 3, ... records, as the views of a query's read buffers arrive.
  std::vector<RecordSpan> spans;
  for (size_t first = 0, n = 1; first < records.count; first += n, ++n) {
    spans.push_back({records.record(first), std::min(n, records.count - first)});
  }
  Mesh first_mesh;
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    MemoryMeshSink sink;
    IsosurfaceOptions options;
    options.threads = threads;
    IsosurfaceExtractor<float> extractor(grid, 0.0, options, &sink);
    ASSERT_TRUE(extractor.Add(spans).ok());
    ASSERT_TRUE(extractor.Finish().ok());
    EXPECT_EQ(extractor.stats().metacells, static_cast<int64_t>(records.count));
    EXPECT_TRUE(testing::SameMesh(testing::ReferenceMarchingCubes(volume, 0.0), sink.mesh()));
    if (threads == 1) first_mesh = sink.TakeMesh();
    else EXPECT_TRUE(sink.mesh().positions == first_mesh.positions && sink.mesh().triangles == first_mesh.triangles);
  }
}

TEST(IsosurfaceTest, CountingSinkCountsWhatTheMeshHolds) {
  const Dims dims = {30, 30, 30};
  const Volume<float> volume = SphereVolume(dims, {14.2, 15.1, 14.7}, 11);
  const Records records = EncodeRecords(volume, 8);
  CountingMeshSink counter;
  IsosurfaceStats stats;
  ASSERT_TRUE(ExtractIsosurface<float>(records.bytes.data(), records.count, MetacellGrid(dims, 8), 0.0, {}, &counter,
                                       &stats)
                  .ok());
  const Mesh expected = testing::ReferenceMarchingCubes(volume, 0.0);
  EXPECT_TRUE(counter.finished());
  EXPECT_EQ(counter.vertices(), expected.vertex_count());
  EXPECT_EQ(counter.triangles(), expected.triangle_count());
  EXPECT_EQ(stats.triangles, expected.triangle_count());
}

class CancelAfter final : public Progress {
 public:
  explicit CancelAfter(uint64_t records) : limit_(records) {}
  void Start(uint64_t) override {}
  void Advance(uint64_t done) override { done_ += done; }
  bool Cancelled() const override { return done_ >= limit_; }

 private:
  uint64_t limit_;
  std::atomic<uint64_t> done_{0};
};

TEST(IsosurfaceTest, CancellationStopsWithoutFinishingTheSink) {
  const Dims dims = {40, 40, 40};
  const Records records = EncodeRecords(SphereVolume(dims, {20, 20, 20}, 15), 4);
  CancelAfter progress(10);
  IsosurfaceOptions options;
  options.records_per_batch = 1;
  options.progress = &progress;
  CountingMeshSink sink;
  const Status s = ExtractIsosurface<float>(records.bytes.data(), records.count, MetacellGrid(dims, 4), 0.0, options,
                                            &sink, nullptr);
  EXPECT_EQ(s.code(), Status::Code::kCancelled);
  EXPECT_FALSE(sink.finished());
}

TEST(IsosurfaceTest, RejectsNanIsovalueAndBadBatchSize) {
  const Dims dims = {9, 9, 9};
  const Records records = EncodeRecords(SphereVolume(dims, {4, 4, 4}, 3), 8);
  CountingMeshSink sink;
  Status s = ExtractIsosurface<float>(records.bytes.data(), records.count, MetacellGrid(dims, 8), std::nan(""), {},
                                      &sink, nullptr);
  EXPECT_EQ(s.message(), "isovalue nan: expected a number");
  IsosurfaceOptions options;
  options.records_per_batch = 0;
  s = ExtractIsosurface<float>(records.bytes.data(), records.count, MetacellGrid(dims, 8), 0, options, &sink, nullptr);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_FALSE(sink.finished());
}

// A sink that fails on its nth call.
class FailingSink final : public MeshSink {
 public:
  explicit FailingSink(int fail_at) : fail_at_(fail_at) {}
  Status AddVertices(std::span<const float>, std::span<const float>) override { return Call(); }
  Status AddTriangles(std::span<const uint32_t>) override { return Call(); }
  Status Finish() override {
    finished_ = true;
    return Status::Ok();
  }
  bool finished() const { return finished_; }

 private:
  Status Call() { return ++calls_ == fail_at_ ? Status::IOError("sink full") : Status::Ok(); }
  int fail_at_, calls_ = 0;
  bool finished_ = false;
};

TEST(IsosurfaceTest, SinkFailureStopsTheExtraction) {
  const Dims dims = {40, 40, 40};
  const Records records = EncodeRecords(SphereVolume(dims, {20, 20, 20}, 15), 4);
  IsosurfaceOptions options;
  options.records_per_batch = 1;
  FailingSink sink(5);
  const Status s = ExtractIsosurface<float>(records.bytes.data(), records.count, MetacellGrid(dims, 4), 0.0, options,
                                            &sink, nullptr);
  EXPECT_EQ(s.message(), "sink full");
  EXPECT_FALSE(sink.finished());
}

}  // namespace
}  // namespace voxstore::query
