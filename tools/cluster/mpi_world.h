// The MPI world of the voxstore binary: starting and finishing MPI, and the world's ranks as a
// Communicator (storage/base/communicator.h).
//
// A plain `voxstore …` never touches MPI: MpiSession::StartIfLaunched starts it only when mpirun
// (or mpiexec) launched this process, which it tells from the environment mpirun sets. main()
// holds the session for the program's lifetime; its destructor calls MPI_Finalize, so every rank
// leaves with the exit status it returns (ranks agree on it with AgreeOnStatus; no MPI_Abort).
// WorldCommunicator() then hands out the ranks of MPI_COMM_WORLD behind the Communicator seam,
// over MPI point-to-point messages with bounded waits. This folder holds the only code that
// includes <mpi.h>; built with VOXSTORE_WITH_MPI=OFF, the session refuses to run under mpirun and
// WorldCommunicator() returns null.
// Thread safety: MPI is started with MPI_THREAD_SERIALIZED (at least FUNNELED): call MPI through
// these objects from one thread at a time; one communicator serves one thread.
#pragma once

#include <chrono>
#include <memory>

#include "storage/base/communicator.h"
#include "voxstore/status.h"

namespace voxstore::tools {

// True when this voxstore was built with MPI (VOXSTORE_WITH_MPI=ON): decided by which of this
// folder's sources was linked, so no other code needs the option as a macro.
bool BuiltWithMpi();

// True when this process was started by mpirun/mpiexec: OMPI_COMM_WORLD_SIZE (Open MPI),
// PMIX_RANK (PMIx) or PMI_SIZE (MPICH / Slurm's PMI) is set.
bool LaunchedByMpirun();

class MpiSession {
 public:
  // Starts MPI when LaunchedByMpirun(), else returns a session that does nothing. Errors: MPI
  // failed to start or lacks thread support, or mpirun launched a build without MPI.
  static Result<std::unique_ptr<MpiSession>> StartIfLaunched(int* argc, char*** argv);
  ~MpiSession();  // MPI_Finalize when this session started MPI
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }

 private:
  explicit MpiSession(bool active) : active_(active) {}
  bool active_;
};

// The ranks of MPI_COMM_WORLD, or null when MPI is not running in this process. Send hands the
// message to MPI and returns (the bytes are copied; sends complete in the background while the
// communicator is used, and its destructor waits up to `timeout` for the last ones); Receive
// polls and gives up after `timeout` with "rank r: no message from rank s (tag t) within 60 s".
// Messages are limited to 2^31 − 1 bytes (MPI's int count); a longer one is an Unsupported error.
std::unique_ptr<Communicator> WorldCommunicator(std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace voxstore::tools
