// Collectives and the in-process communicator: what cluster code relies on — ordered delivery per
// (source, tag), the same agreed Status on every rank, and bounded waits when a rank goes missing.
#include "storage/base/communicator.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <thread>

namespace voxstore {
namespace {

using namespace std::chrono_literals;

std::vector<std::byte> Bytes(const std::string& text) {
  std::vector<std::byte> bytes(text.size());
  for (size_t i = 0; i < text.size(); ++i) bytes[i] = static_cast<std::byte>(text[i]);
  return bytes;
}

std::string Text(const std::vector<std::byte>& bytes) {
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// Runs body(comm) on one thread per rank and waits for all of them.
void RunRanks(std::vector<std::unique_ptr<Communicator>>& ranks, const std::function<void(Communicator&)>& body) {
  std::vector<std::thread> threads;
  for (auto& comm : ranks) threads.emplace_back([&body, c = comm.get()] { body(*c); });
  for (auto& t : threads) t.join();
}

TEST(CommunicatorTest, GatherToRootCollectsEveryRankInRankOrder) {
  for (int p = 1; p <= 5; ++p) {
    auto ranks = MakeInProcessCommunicators(p, 10s);
    std::vector<std::vector<std::vector<std::byte>>> got(p);
    RunRanks(ranks, [&](Communicator& comm) {
      auto gathered = GatherToRoot(comm, 3, Bytes("from " + std::to_string(comm.rank())));
      ASSERT_TRUE(gathered.ok()) << gathered.status().message();
      got[comm.rank()] = *gathered;
    });
    ASSERT_EQ(got[0].size(), static_cast<size_t>(p));
    for (int r = 0; r < p; ++r) EXPECT_EQ(Text(got[0][r]), "from " + std::to_string(r));
    for (int r = 1; r < p; ++r) EXPECT_TRUE(got[r].empty());
  }
}

TEST(CommunicatorTest, BroadcastGivesEveryRankTheRootsBytes) {
  auto ranks = MakeInProcessCommunicators(4, 10s);
  std::vector<std::string> got(4);
  RunRanks(ranks, [&](Communicator& comm) {
    auto bytes = BroadcastFromRoot(comm, 0, Bytes(comm.rank() == 0 ? "camera" : "ignored"));
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    got[comm.rank()] = Text(*bytes);
  });
  for (const auto& text : got) EXPECT_EQ(text, "camera");
}

TEST(CommunicatorTest, MessagesArriveInOrderPerTagAndTagsAreIndependent) {
  auto ranks = MakeInProcessCommunicators(2, 10s);
  ASSERT_TRUE(ranks[0]->Send(1, 1, Bytes("a")).ok());
  ASSERT_TRUE(ranks[0]->Send(1, 1, Bytes("b")).ok());
  ASSERT_TRUE(ranks[0]->Send(1, 2, Bytes("c")).ok());
  EXPECT_EQ(Text(ranks[1]->Receive(0, 2).value()), "c");
  EXPECT_EQ(Text(ranks[1]->Receive(0, 1).value()), "a");
  EXPECT_EQ(Text(ranks[1]->Receive(0, 1).value()), "b");
}

TEST(CommunicatorTest, AgreeOnStatusIsOkOnlyWhenEveryRankIs) {
  auto ranks = MakeInProcessCommunicators(3, 10s);
  std::vector<Status> agreed(3);
  RunRanks(ranks, [&](Communicator& comm) { agreed[comm.rank()] = AgreeOnStatus(comm, 5, Status::Ok()); });
  for (const auto& s : agreed) EXPECT_TRUE(s.ok()) << s.message();
}

TEST(CommunicatorTest, AgreeOnStatusGivesEveryRankTheLowestFailingRanksError) {
  auto ranks = MakeInProcessCommunicators(4, 10s);
  std::vector<Status> agreed(4);
  RunRanks(ranks, [&](Communicator& comm) {
    Status mine = Status::Ok();
    if (comm.rank() == 2) mine = Status::NotFound("partition 2: no time step 7");
    if (comm.rank() == 3) mine = Status::Corruption("partition 3: chunk 4 checksum mismatch");
    agreed[comm.rank()] = AgreeOnStatus(comm, 5, mine);
  });
  for (const auto& s : agreed) {
    EXPECT_EQ(s.code(), Status::Code::kNotFound);
    EXPECT_EQ(s.message(), "rank 2: partition 2: no time step 7");
  }
}

TEST(CommunicatorTest, AFailureThatNamesItsRankIsNotPrefixedTwice) {
  auto ranks = MakeInProcessCommunicators(2, 10s);
  std::vector<Status> agreed(2);
  RunRanks(ranks, [&](Communicator& comm) {
    Status mine = comm.rank() == 1 ? Status::IOError("rank 1: no message from rank 0 (tag 9) within 1 s") : Status::Ok();
    agreed[comm.rank()] = AgreeOnStatus(comm, 5, mine);
  });
  for (const auto& s : agreed) EXPECT_EQ(s.message(), "rank 1: no message from rank 0 (tag 9) within 1 s");
}

TEST(CommunicatorTest, ASingleRankKeepsItsOwnErrorUnprefixed) {
  auto ranks = MakeInProcessCommunicators(1, 10s);
  const Status agreed = AgreeOnStatus(*ranks[0], 5, Status::NotFound("store s: no time step 7"));
  EXPECT_EQ(agreed.code(), Status::Code::kNotFound);
  EXPECT_EQ(agreed.message(), "store s: no time step 7");
  EXPECT_TRUE(AgreeOnStatus(*ranks[0], 5, Status::Ok()).ok());
}

TEST(CommunicatorTest, ReceiveFromASilentRankTimesOutWithOneLine) {
  auto ranks = MakeInProcessCommunicators(2, 50ms);
  auto got = ranks[1]->Receive(0, 7);
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.status().message(), "rank 1: no message from rank 0 (tag 7) within 50 ms");
}

TEST(CommunicatorTest, AMissingRankMakesEveryOtherRankFailInsteadOfHanging) {
  auto ranks = MakeInProcessCommunicators(3, 100ms);
  std::vector<Status> agreed(2);
  std::vector<std::thread> threads;
  for (int r = 0; r < 2; ++r) {
    threads.emplace_back([&, r] { agreed[r] = AgreeOnStatus(*ranks[r], 5, Status::Ok()); });
  }
  for (auto& t : threads) t.join();
  // Rank 1 may time out on the verdict before the root gives up on rank 2; either way it fails.
  EXPECT_FALSE(agreed[1].ok());
  EXPECT_EQ(agreed[0].message(), "rank 0: no message from rank 2 (tag 5) within 100 ms");
}

TEST(CommunicatorTest, BadPeerIsAnError) {
  auto ranks = MakeInProcessCommunicators(2, 50ms);
  EXPECT_EQ(ranks[0]->Send(0, 1, {}).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(ranks[0]->Send(2, 1, {}).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(ranks[0]->Receive(-1, 1).status().code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace voxstore
