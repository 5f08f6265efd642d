#include <unistd.h>

#include <iostream>

#include "tools/cluster/mpi_world.h"
#include "tools/command.h"

int main(int argc, char** argv) {
  // Under mpirun every rank starts MPI here and finalizes it when main returns; otherwise nothing.
  auto mpi = voxstore::tools::MpiSession::StartIfLaunched(&argc, &argv);
  if (!mpi.ok()) {
    std::cerr << "voxstore: " << mpi.status().message() << "\n";
    return 1;
  }
  std::vector<std::string> args(argv + 1, argv + argc);
  voxstore::tools::CommandContext ctx{voxstore::DefaultFileSystem(), std::cout, std::cerr,
                                      isatty(STDOUT_FILENO) != 0};
  return voxstore::tools::RunVoxstore(args, ctx);
}
