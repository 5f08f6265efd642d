// The MPI communicator under the real mpirun: messages and collectives between processes,
// compositing across processes, bounded waits, and no MPI at all without mpirun.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/test_support.h"
#include "tests/tools/cluster/mpirun.h"

namespace voxstore {
namespace {

using testing::RunCommand;

int RunDriver(int ranks, const std::string& args, std::string* output) {
  return RunCommand(testing::Mpirun(ranks) + VOXSTORE_MPI_DRIVER + " " + args + " 2>&1", output);
}

TEST(MpiWorldTest, RanksExchangeMessagesOfEverySizeAndRunTheCollectives) {
  VOXSTORE_REQUIRE_MPIRUN();
  for (int ranks : {2, 3, 4}) {
    std::string output;
    EXPECT_EQ(RunDriver(ranks, "exchange", &output), 0) << output;
    EXPECT_NE(output.find("ok\n"), std::string::npos) << ranks << " ranks: " << output;
  }
}

TEST(MpiWorldTest, CompositeAcrossProcessesEqualsTheSingleProcessFrame) {
  VOXSTORE_REQUIRE_MPIRUN();
  for (int ranks : {1, 2, 3, 4}) {
    std::string output;
    EXPECT_EQ(RunDriver(ranks, "composite 75 61", &output), 0) << output;
    EXPECT_NE(output.find("composite of " + std::to_string(ranks) + " ranks: 0 pixels differ\nok\n"), std::string::npos)
        << output;
  }
}

TEST(MpiWorldTest, AWaitForASilentPeerEndsWithOneLine) {
  VOXSTORE_REQUIRE_MPIRUN();
  std::string output;
  EXPECT_NE(RunDriver(2, "silent-peer", &output), 0);
  EXPECT_NE(output.find("rank 0: no message from rank 1 (tag 5) within 300 ms"), std::string::npos) << output;
}

TEST(MpiWorldTest, AnUnreceivedSendDoesNotKeepTheRanksFromExiting) {
  VOXSTORE_REQUIRE_MPIRUN();
  std::string output;
  EXPECT_EQ(RunDriver(2, "unreceived-send", &output), 0) << output;
  EXPECT_NE(output.find("ok\n"), std::string::npos) << output;
}

TEST(MpiWorldTest, WithoutMpirunThereIsNoWorld) {
  std::string output;
  EXPECT_EQ(RunCommand(std::string(VOXSTORE_MPI_DRIVER) + " world 2>&1", &output), 0);
  EXPECT_EQ(output, "no world\n");
}

}  // namespace
}  // namespace voxstore
