// How the cluster tests launch the real mpirun.
#pragma once

#include <unistd.h>

#include <string>

#include "tests/support/test_support.h"

namespace voxstore::testing {

// Why the mpirun tests cannot run here, or empty when they can. VOXSTORE_WITH_MPI is defined by
// the tests' CMakeLists (0 or 1).
inline std::string MpirunUnavailable() {
  if (!VOXSTORE_WITH_MPI) return "voxstore was built without MPI";
  std::string out;
  return RunCommand("command -v mpirun", &out) == 0 ? "" : "mpirun is not installed";
}

// The command line prefix that runs a program on `ranks` local processes. Open MPI refuses root
// without --allow-run-as-root. Its shared-memory transport copies large messages with CMA
// (process_vm_readv), which containers without ptrace permission refuse; the copy-in/copy-out
// path works everywhere, so the tests use it. Open MPI does not free its own allocations at exit
// (some in plugins it has unloaded, so no suppression can name them): a sanitizer build launched
// by mpirun turns leak detection off.
inline std::string Mpirun(int ranks) {
  return "OMPI_MCA_btl_vader_single_copy_mechanism=none ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 "
         "timeout 120 mpirun -np " + std::to_string(ranks) +
         " --oversubscribe " + (geteuid() == 0 ? "--allow-run-as-root " : "");
}

}  // namespace voxstore::testing

#define VOXSTORE_REQUIRE_MPIRUN()                                                   \
  if (const std::string why = ::voxstore::testing::MpirunUnavailable(); !why.empty()) \
  GTEST_SKIP() << why
