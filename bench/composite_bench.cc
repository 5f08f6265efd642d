// composite_bench: the time of sort-last compositing (render/composite/binary_swap.h) for p ranks
// and a frame size, median over repetitions. Without mpirun it runs p = 2 and 4 ranks as threads
// of this process; under `mpirun -np p` it runs the world's p processes (the MPI communicator).
// Each rank's frame is its share of two spheres and random triangles rasterized at that size.
// Usage: composite_bench [REPS]  (default 9). Prints one line per (p, size) on rank 0.
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "render/composite/binary_swap.h"
#include "render/raster/rasterizer.h"
#include "tests/render/raster/test_meshes.h"
#include "tools/cluster/mpi_world.h"

namespace voxstore {
namespace {

using namespace std::chrono_literals;

Image Frame(int rank, int size, int pixels) {
  const render::testing::TestMesh mesh = render::testing::CompositeScene();
  render::Rasterizer rasterizer(render::testing::CompositeSceneCamera(pixels, pixels));
  (void)rasterizer.AddTriangles(mesh.positions, render::testing::ShareOfTriangles(mesh, rank, size));
  return rasterizer.TakeImage();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One rank's repetitions; returns its composite times in seconds.
Result<std::vector<double>> RunRank(Communicator& comm, int pixels, int reps, uint64_t* bytes_sent) {
  const Image frame = Frame(comm.rank(), comm.size(), pixels);
  std::vector<double> seconds;
  for (int r = 0; r < reps; ++r) {
    render::CompositeStats stats;
    VOXSTORE_RETURN_IF_ERROR(render::CompositeFrames(comm, frame, &stats).status());
    seconds.push_back(stats.seconds);
    *bytes_sent = stats.bytes_sent;
  }
  return seconds;
}

void Print(const char* how, int p, int pixels, int reps, const std::vector<double>& seconds, uint64_t bytes) {
  std::printf("composite %s p=%d %dx%d: median %.2f ms, min %.2f ms over %d reps; rank 0 sent %.1f MB\n", how, p,
              pixels, pixels, Median(seconds) * 1e3, *std::min_element(seconds.begin(), seconds.end()) * 1e3, reps,
              bytes / 1e6);
}

int Run(int reps) {
  const int sizes[] = {512, 1024};
  if (auto world = tools::WorldCommunicator(120s)) {
    for (int pixels : sizes) {
      uint64_t bytes = 0;
      auto seconds = RunRank(*world, pixels, reps, &bytes);
      if (!seconds.ok()) {
        std::fprintf(stderr, "composite_bench: %s\n", seconds.status().message().c_str());
        return 1;
      }
      if (world->rank() == 0) Print("mpi", world->size(), pixels, reps, *seconds, bytes);
    }
    return 0;
  }
  for (int p : {2, 4}) {
    for (int pixels : sizes) {
      auto comms = MakeInProcessCommunicators(p, 120s);
      std::vector<Result<std::vector<double>>> results(p, Status::Cancelled("not run"));
      uint64_t bytes = 0, ignored = 0;
      std::vector<std::thread> threads;
      for (int r = 0; r < p; ++r) {
        threads.emplace_back([&, r] { results[r] = RunRank(*comms[r], pixels, reps, r == 0 ? &bytes : &ignored); });
      }
      for (auto& t : threads) t.join();
      for (const auto& result : results) {
        if (!result.ok()) {
          std::fprintf(stderr, "composite_bench: %s\n", result.status().message().c_str());
          return 1;
        }
      }
      Print("threads", p, pixels, reps, *results[0], bytes);
    }
  }
  return 0;
}

}  // namespace
}  // namespace voxstore

int main(int argc, char** argv) {
  auto session = voxstore::tools::MpiSession::StartIfLaunched(&argc, &argv);
  if (!session.ok()) {
    std::fprintf(stderr, "composite_bench: %s\n", session.status().message().c_str());
    return 1;
  }
  return voxstore::Run(argc > 1 ? std::stoi(argv[1]) : 9);
}
