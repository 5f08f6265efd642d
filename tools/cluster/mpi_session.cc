// MpiSession over Open MPI: MPI_Init_thread when mpirun launched this process, MPI_Finalize at exit.
#include <mpi.h>

#include <string>

#include "tools/cluster/mpi_world.h"

namespace voxstore::tools {

bool BuiltWithMpi() { return true; }

Result<std::unique_ptr<MpiSession>> MpiSession::StartIfLaunched(int* argc, char*** argv) {
  if (!LaunchedByMpirun()) return std::unique_ptr<MpiSession>(new MpiSession(false));
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    return Status::IOError("mpirun: MPI_Init_thread failed");
  }
  auto session = std::unique_ptr<MpiSession>(new MpiSession(true));  // finalizes on the error below too
  if (provided < MPI_THREAD_FUNNELED) {
    return Status::Unsupported("mpirun: MPI provides thread level " + std::to_string(provided) +
                               ", expected at least MPI_THREAD_FUNNELED");
  }
  return session;
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

}  // namespace voxstore::tools
