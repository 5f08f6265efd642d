// The MPI world of a build without MPI (VOXSTORE_WITH_MPI=OFF): there is never a world.
#include "tools/cluster/mpi_world.h"

namespace voxstore::tools {

bool BuiltWithMpi() { return false; }

Result<std::unique_ptr<MpiSession>> MpiSession::StartIfLaunched(int*, char***) {
  if (LaunchedByMpirun()) {
    return Status::Unsupported("mpirun: this voxstore was built without MPI (VOXSTORE_WITH_MPI=OFF)");
  }
  return std::unique_ptr<MpiSession>(new MpiSession(false));
}

MpiSession::~MpiSession() = default;

std::unique_ptr<Communicator> WorldCommunicator(std::chrono::milliseconds) { return nullptr; }

}  // namespace voxstore::tools
