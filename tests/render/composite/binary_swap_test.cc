#include "render/composite/binary_swap.h"

#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <thread>

#include "render/raster/rasterizer.h"
#include "tests/render/raster/test_meshes.h"

namespace voxstore::render {
namespace {

using namespace std::chrono_literals;
using testing::CompositeScene;
using testing::TestMesh;

Image RasterizeShare(const Camera& camera, const TestMesh& mesh, int rank, int size) {
  Rasterizer rasterizer(camera);
  EXPECT_TRUE(rasterizer.AddTriangles(mesh.positions, testing::ShareOfTriangles(mesh, rank, size)).ok());
  return rasterizer.TakeImage();
}

// Runs `body(rank, comm)` on one thread per rank.
template <typename Body>
void RunRanks(int size, std::chrono::milliseconds timeout, Body body) {
  auto comms = MakeInProcessCommunicators(size, timeout);
  std::vector<std::thread> threads;
  for (int r = 0; r < size; ++r) threads.emplace_back([&, r] { body(r, *comms[r]); });
  for (auto& t : threads) t.join();
}

TEST(BinarySwapTest, CompositeOfPerRankFramesEqualsTheSingleProcessFrame) {
  const TestMesh mesh = CompositeScene();
  // An odd pixel count, so the swapped halves are uneven.
  const Camera camera = testing::CompositeSceneCamera(75, 61);
  const Image reference = RasterizeShare(camera, mesh, 0, 1);
  for (int size = 1; size <= 8; ++size) {
    std::vector<Result<Image>> results(size, Status::IOError("not run"));
    std::vector<CompositeStats> stats(size);
    RunRanks(size, 10s, [&](int rank, Communicator& comm) {
      results[rank] = CompositeFrames(comm, RasterizeShare(camera, mesh, rank, size), &stats[rank]);
    });
    for (int r = 0; r < size; ++r) ASSERT_TRUE(results[r].ok()) << size << " ranks: " << results[r].status().message();
    EXPECT_EQ(results[0]->depth, reference.depth) << size << " ranks";
    EXPECT_EQ(results[0]->rgba, reference.rgba) << size << " ranks";
    int swappers = 1;
    while (swappers * 2 <= size) swappers *= 2;
    for (int r = 1; r < size; ++r) EXPECT_EQ(results[r]->width, 0) << "rank " << r;
    for (int r = 0; r < size; ++r) {
      EXPECT_EQ(stats[r].folded, r >= swappers) << size << " ranks, rank " << r;
      EXPECT_EQ(stats[r].swap_rounds, r >= swappers ? 0 : std::countr_zero(static_cast<unsigned>(swappers)));
    }
  }
}

TEST(BinarySwapTest, FramesOfAnotherSizeAreAnErrorNamingTheRank) {
  std::vector<Status> results(2);
  RunRanks(2, 300ms, [&](int rank, Communicator& comm) {
    results[rank] = CompositeFrames(comm, rank == 0 ? Image(8, 8) : Image(8, 4)).status();
  });
  EXPECT_EQ(results[0].message(), "composite: rank 1 sent a 8x4 frame, expected 8x8");
  EXPECT_FALSE(results[1].ok());
}

TEST(BinarySwapTest, ARankThatNeverJoinsIsATimeoutNotAHang) {
  std::vector<Status> results(4);
  RunRanks(4, 200ms, [&](int rank, Communicator& comm) {
    if (rank != 3) results[rank] = CompositeFrames(comm, Image(16, 16)).status();
  });
  for (int r = 0; r < 3; ++r) EXPECT_FALSE(results[r].ok()) << "rank " << r;
  EXPECT_NE(results[1].message().find("no message from rank 3"), std::string::npos) << results[1].message();
}

}  // namespace
}  // namespace voxstore::render
