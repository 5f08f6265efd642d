// A small MPI program for mpi_world_test: runs one scenario of the MPI communicator on every rank
// and prints what rank 0 saw. Usage: mpi_world_driver exchange | composite W H | silent-peer |
// unreceived-send | world.
#include <cstring>
#include <iostream>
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

std::vector<std::byte> Pattern(int from, int to, size_t size) {
  std::vector<std::byte> bytes(size);
  for (size_t k = 0; k < size; ++k) bytes[k] = static_cast<std::byte>((k * 31 + from * 7 + to) & 0xff);
  return bytes;
}

// Every rank sends every other rank an empty, a one-byte and a 3 MB message, then checks what it
// got; then the collectives.
Status Exchange(Communicator& comm) {
  const std::vector<size_t> sizes = {0, 1, (3u << 20) + static_cast<size_t>(comm.rank())};
  for (int to = 0; to < comm.size(); ++to) {
    if (to == comm.rank()) continue;
    for (size_t size : sizes) VOXSTORE_RETURN_IF_ERROR(comm.Send(to, 7, Pattern(comm.rank(), to, size)));
  }
  for (int from = 0; from < comm.size(); ++from) {
    if (from == comm.rank()) continue;
    for (size_t k = 0; k < sizes.size(); ++k) {
      VOXSTORE_ASSIGN_OR_RETURN(auto bytes, comm.Receive(from, 7));
      const size_t size = k == 2 ? (3u << 20) + static_cast<size_t>(from) : sizes[k];
      if (bytes != Pattern(from, comm.rank(), size)) {
        return Status::Corruption("message " + std::to_string(k) + " from rank " + std::to_string(from) + " differs");
      }
    }
  }
  const std::byte mine{static_cast<unsigned char>(comm.rank())};
  VOXSTORE_ASSIGN_OR_RETURN(auto gathered, GatherToRoot(comm, 8, std::span(&mine, 1)));
  for (size_t r = 0; r < gathered.size(); ++r) {
    if (gathered[r].size() != 1 || gathered[r][0] != std::byte(r)) return Status::Corruption("gather differs");
  }
  const std::string word = "broadcast";
  VOXSTORE_ASSIGN_OR_RETURN(auto got, BroadcastFromRoot(comm, 9, std::as_bytes(std::span(word))));
  if (std::string(reinterpret_cast<const char*>(got.data()), got.size()) != word) {
    return Status::Corruption("broadcast differs");
  }
  return Status::Ok();
}

Status Composite(Communicator& comm, int width, int height) {
  const render::testing::TestMesh mesh = render::testing::CompositeScene();
  const Camera camera = render::testing::CompositeSceneCamera(width, height);
  render::Rasterizer mine(camera);
  VOXSTORE_RETURN_IF_ERROR(
      mine.AddTriangles(mesh.positions, render::testing::ShareOfTriangles(mesh, comm.rank(), comm.size())));
  render::CompositeStats stats;
  VOXSTORE_ASSIGN_OR_RETURN(Image composite, render::CompositeFrames(comm, mine.TakeImage(), &stats));
  if (comm.rank() != 0) return Status::Ok();
  render::Rasterizer all(camera);
  VOXSTORE_RETURN_IF_ERROR(all.AddTriangles(mesh.positions, mesh.indices));
  size_t differ = 0;
  for (size_t p = 0; p < composite.depth.size(); ++p) {
    differ += composite.depth[p] != all.image().depth[p] ||
              std::memcmp(&composite.rgba[4 * p], &all.image().rgba[4 * p], 4 * sizeof(float)) != 0;
  }
  std::cout << "composite of " << comm.size() << " ranks: " << differ << " pixels differ\n";
  return Status::Ok();
}

int Run(const std::vector<std::string>& args) {
  const std::string mode = args.empty() ? "" : args[0];
  if (mode == "world") {
    std::cout << (tools::WorldCommunicator() ? "world" : "no world") << "\n";
    return 0;
  }
  auto comm = tools::WorldCommunicator(mode == "exchange" || mode == "composite" ? 20s : 300ms);
  if (!comm) {
    std::cout << "no world\n";
    return 1;
  }
  Status status;
  if (mode == "exchange") {
    status = Exchange(*comm);
  } else if (mode == "composite" && args.size() == 3) {
    status = Composite(*comm, std::stoi(args[1]), std::stoi(args[2]));
  } else if (mode == "silent-peer") {
    // Rank 1 never sends, and outlives rank 0's wait (were it to wait for rank 0's status with the
    // same 300 ms, whichever timed out first would end the job): rank 0's wait must end in one line.
    if (comm->rank() != 0) {
      std::this_thread::sleep_for(2s);
      return 0;
    }
    status = comm->Receive(1, 5).status();
    std::cout << (status.ok() ? "ok" : status.message()) << std::endl;
    return status.ok() ? 0 : 1;
  } else if (mode == "unreceived-send") {
    // Rank 0 sends a message too large to be buffered that nobody receives; both must exit.
    if (comm->rank() == 0) status = comm->Send(1, 5, std::vector<std::byte>(8 << 20));
  } else {
    std::cerr << "usage: mpi_world_driver exchange | composite W H | silent-peer | unreceived-send | world\n";
    return 2;
  }
  status = AgreeOnStatus(*comm, 6, status);
  if (comm->rank() == 0) std::cout << (status.ok() ? "ok" : status.message()) << "\n";
  return status.ok() ? 0 : 1;
}

}  // namespace
}  // namespace voxstore

int main(int argc, char** argv) {
  auto session = voxstore::tools::MpiSession::StartIfLaunched(&argc, &argv);
  if (!session.ok()) {
    std::cerr << session.status().message() << "\n";
    return 1;
  }
  return voxstore::Run(std::vector<std::string>(argv + 1, argv + argc));
}
