// tools/query_image: the sink that rasterizes a streaming mesh, the --image/--camera checks, and
// one image written by rank 0 that equals the image of one process.
#include "tools/query_image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "tests/render/raster/test_meshes.h"

namespace voxstore::tools {
namespace {

using namespace std::chrono_literals;
using render::testing::TestMesh;

constexpr char kCameraJson[] =
    R"({"eye":[0,30,0], "center":[0,0,0], "up":[0,0,1], "fovy_deg":45, "width":75, "height":61})";

// Streams the triangles `indices` of `mesh` into `sink` in pieces: the vertices in chunks, each
// chunk followed by the triangles whose corners have all arrived.
Status Stream(const TestMesh& mesh, const std::vector<uint32_t>& indices, MeshSink* sink) {
  constexpr size_t kVerticesPerPiece = 97;
  const size_t vertices = mesh.positions.size() / 3;
  std::vector<bool> sent(indices.size() / 3, false);
  for (size_t v = 0; v < vertices; v += kVerticesPerPiece) {
    const size_t end = std::min(vertices, v + kVerticesPerPiece);
    VOXSTORE_RETURN_IF_ERROR(
        sink->AddVertices(std::span(mesh.positions).subspan(3 * v, 3 * (end - v)), std::span<const float>()));
    std::vector<uint32_t> ready;
    for (size_t t = 0; t < sent.size(); ++t) {
      const uint32_t* c = &indices[3 * t];
      if (!sent[t] && std::max({c[0], c[1], c[2]}) < end) {
        ready.insert(ready.end(), c, c + 3);
        sent[t] = true;
      }
    }
    VOXSTORE_RETURN_IF_ERROR(sink->AddTriangles(ready));
  }
  return sink->Finish();
}

std::unique_ptr<QueryImage> OpenImage(FileSystem* fs, const std::string& path) {
  EXPECT_TRUE(WriteFileAtomically(fs, "cam.json", kCameraJson).ok());
  auto image = QueryImage::Open(fs, {path, "cam.json"});
  EXPECT_TRUE(image.ok()) << image.status().message();
  return image.ok() ? std::move(*image) : nullptr;
}

TEST(RasterizingMeshSinkTest, DrawsAStreamedMeshLikeTheWholeMeshAndPassesItOn) {
  const TestMesh mesh = render::testing::CompositeScene();
  const Camera camera = render::testing::CompositeSceneCamera(75, 61);
  MemoryMeshSink next;
  RasterizingMeshSink sink(camera, &next);
  ASSERT_TRUE(Stream(mesh, mesh.indices, &sink).ok());
  render::Rasterizer whole(camera);
  ASSERT_TRUE(whole.AddTriangles(mesh.positions, mesh.indices).ok());
  EXPECT_EQ(sink.rasterizer().stats().triangles, mesh.triangles());
  const Image image = sink.TakeImage();
  EXPECT_EQ(image.depth, whole.image().depth);
  EXPECT_EQ(image.rgba, whole.image().rgba);
  EXPECT_TRUE(next.finished());
  EXPECT_EQ(next.mesh().positions, mesh.positions);
  EXPECT_EQ(next.mesh().triangle_count(), mesh.triangles());
}

TEST(QueryImageTest, ChecksTheFlagsAndTheCamera) {
  auto fs = NewMemoryFileSystem();
  auto none = QueryImage::Open(fs.get(), {});
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, nullptr);
  EXPECT_EQ(QueryImage::Open(fs.get(), {"out.png", ""}).status().message(),
            "--image and --camera: give both or neither");
  ASSERT_TRUE(WriteFileAtomically(fs.get(), "bad.json", R"({"eye":[0,0,1]})").ok());
  EXPECT_EQ(QueryImage::Open(fs.get(), {"out.png", "bad.json"}).status().message(), "bad.json: missing \"center\"");
  EXPECT_FALSE(QueryImage::Open(fs.get(), {"out.png", "missing.json"}).ok());
  ASSERT_TRUE(WriteFileAtomically(fs.get(), "cam.json", kCameraJson).ok());
  EXPECT_FALSE(QueryImage::Open(fs.get(), {"out.jpg", "cam.json"}).ok());
}

TEST(QueryImageTest, RankZeroWritesTheImageOfOneProcess) {
  const TestMesh mesh = render::testing::CompositeScene();
  auto single_fs = NewMemoryFileSystem();
  auto single = OpenImage(single_fs.get(), "single.exr");
  ASSERT_NE(single, nullptr);
  auto sink = single->MakeSink(nullptr);
  ASSERT_TRUE(Stream(mesh, mesh.indices, sink.get()).ok());
  ASSERT_TRUE(single->Write(single_fs.get(), sink.get(), nullptr, nullptr).ok());
  auto expected = render::ReadExr(single_fs.get(), "single.exr");
  ASSERT_TRUE(expected.ok()) << expected.status().message();

  constexpr int kRanks = 3;
  auto fs = NewMemoryFileSystem();  // rank 0's disk; the other ranks write nothing
  auto image = OpenImage(fs.get(), "ranks.exr");
  ASSERT_NE(image, nullptr);
  auto comms = MakeInProcessCommunicators(kRanks, 10s);
  std::vector<Status> results(kRanks);
  std::vector<std::thread> threads;
  for (int r = 0; r < kRanks; ++r) {
    threads.emplace_back([&, r] {
      auto mine = image->MakeSink(nullptr);
      results[r] = Stream(mesh, render::testing::ShareOfTriangles(mesh, r, kRanks), mine.get());
      if (results[r].ok()) results[r] = image->Write(fs.get(), mine.get(), comms[r].get(), nullptr);
    });
  }
  for (auto& t : threads) t.join();
  for (int r = 0; r < kRanks; ++r) ASSERT_TRUE(results[r].ok()) << results[r].message();
  auto composite = render::ReadExr(fs.get(), "ranks.exr");
  ASSERT_TRUE(composite.ok()) << composite.status().message();
  EXPECT_EQ(composite->depth, expected->depth);
  EXPECT_EQ(composite->rgba, expected->rgba);
}

TEST(QueryImageTest, GatherImageSecondsGivesRankZeroEveryRanksFiguresByRank) {
  constexpr int kRanks = 3;
  auto comms = MakeInProcessCommunicators(kRanks, 10s);
  std::vector<Result<std::vector<ImageSeconds>>> results(kRanks, std::vector<ImageSeconds>());
  std::vector<std::thread> threads;
  for (int r = 0; r < kRanks; ++r) {
    threads.emplace_back([&, r] { results[r] = GatherImageSeconds(*comms[r], {0.5 + r, 2.0 * r}); });
  }
  for (auto& t : threads) t.join();
  ASSERT_TRUE(results[0].ok()) << results[0].status().message();
  ASSERT_EQ(results[0]->size(), static_cast<size_t>(kRanks));
  for (int r = 0; r < kRanks; ++r) {
    EXPECT_EQ((*results[0])[r].rasterization, 0.5 + r);
    EXPECT_EQ((*results[0])[r].compositing, 2.0 * r);
  }
  for (int r = 1; r < kRanks; ++r) {
    ASSERT_TRUE(results[r].ok()) << results[r].status().message();
    EXPECT_TRUE(results[r]->empty());
  }
}

}  // namespace
}  // namespace voxstore::tools
