// The MPI communicator under the real mpirun: messages and collectives between processes,
// compositing across processes, bounded waits, and no MPI at all without mpirun.
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>

#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using testing::RunCommand;

bool HaveMpirun() {
  std::string out;
  return RunCommand("command -v mpirun", &out) == 0;
}

// Runs the driver on `ranks` processes. Open MPI refuses root without --allow-run-as-root. Its
// shared-memory transport copies large messages with CMA (process_vm_readv), which containers
// without ptrace permission refuse; the copy-in/copy-out path works everywhere, so it is used.
int RunDriver(int ranks, const std::string& args, std::string* output) {
  const std::string command = "OMPI_MCA_btl_vader_single_copy_mechanism=none timeout 120 mpirun -np " +
                              std::to_string(ranks) + " --oversubscribe " +
                              (geteuid() == 0 ? "--allow-run-as-root " : "") + VOXSTORE_MPI_DRIVER + " " + args +
                              " 2>&1";
  return RunCommand(command, output);
}

#define REQUIRE_MPIRUN() \
  if (!HaveMpirun()) GTEST_SKIP() << "mpirun is not installed"

TEST(MpiWorldTest, RanksExchangeMessagesOfEverySizeAndRunTheCollectives) {
  REQUIRE_MPIRUN();
  for (int ranks : {2, 3, 4}) {
    std::string output;
    EXPECT_EQ(RunDriver(ranks, "exchange", &output), 0) << output;
    EXPECT_EQ(output, "ok\n") << ranks << " ranks";
  }
}

TEST(MpiWorldTest, CompositeAcrossProcessesEqualsTheSingleProcessFrame) {
  REQUIRE_MPIRUN();
  for (int ranks : {1, 2, 3, 4}) {
    std::string output;
    EXPECT_EQ(RunDriver(ranks, "composite 75 61", &output), 0) << output;
    EXPECT_EQ(output, "composite of " + std::to_string(ranks) + " ranks: 0 pixels differ\nok\n");
  }
}

TEST(MpiWorldTest, AWaitForASilentPeerEndsWithOneLine) {
  REQUIRE_MPIRUN();
  std::string output;
  EXPECT_NE(RunDriver(2, "silent-peer", &output), 0);
  EXPECT_NE(output.find("rank 0: no message from rank 1 (tag 5) within 300 ms"), std::string::npos) << output;
}

TEST(MpiWorldTest, AnUnreceivedSendDoesNotKeepTheRanksFromExiting) {
  REQUIRE_MPIRUN();
  std::string output;
  EXPECT_EQ(RunDriver(2, "unreceived-send", &output), 0) << output;
  EXPECT_EQ(output, "ok\n");
}

TEST(MpiWorldTest, WithoutMpirunThereIsNoWorld) {
  std::string output;
  EXPECT_EQ(RunCommand(std::string(VOXSTORE_MPI_DRIVER) + " world 2>&1", &output), 0);
  EXPECT_EQ(output, "no world\n");
}

}  // namespace
}  // namespace voxstore
