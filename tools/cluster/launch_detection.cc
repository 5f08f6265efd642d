#include <cstdlib>

#include "tools/cluster/mpi_world.h"

namespace voxstore::tools {

bool LaunchedByMpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

}  // namespace voxstore::tools
