// Communicator: the message-passing seam of cluster mode (dissertation §4.4, §4.6).
//
// Distributed queries and sort-last compositing talk to other ranks only through this interface,
// so the same code runs over Open MPI (tools/cluster/, one process per rank under mpirun) and over
// threads of one process (MakeInProcessCommunicators, for tests). Messages are byte strings
// matched by (source, tag) and delivered in the order they were sent, as MPI guarantees.
// Every wait is bounded: a rank whose peer died or never sends gets a one-line error after the
// communicator's timeout instead of hanging.
// Thread safety: one Communicator is used by one thread at a time (its rank's thread).
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "voxstore/status.h"

namespace voxstore {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Sends one message to rank `to` (any rank but this one) with `tag` >= 0.
  virtual Status Send(int to, int tag, std::span<const std::byte> bytes) = 0;
  // The next message from `from` with `tag`; after the timeout a one-line error such as
  // "rank 1: no message from rank 0 (tag 7) within 60 s". Errors name the rank that saw them, so
  // AgreeOnStatus passes them on without prefixing the rank again.
  virtual Result<std::vector<std::byte>> Receive(int from, int tag) = 0;
};

// Collectives built only on Send/Receive, so every communicator shares one implementation.
// Each uses `tag` for all of its messages; a caller must not interleave two collectives on one tag.

// Rank 0 gets size() entries (its own first); the other ranks get an empty vector.
Result<std::vector<std::vector<std::byte>>> GatherToRoot(Communicator& comm, int tag,
                                                         std::span<const std::byte> mine);
// Every rank gets rank 0's `bytes_at_root` (ignored on the other ranks).
Result<std::vector<std::byte>> BroadcastFromRoot(Communicator& comm, int tag,
                                                 std::span<const std::byte> bytes_at_root);
// Every rank returns the same Status: OK when every rank passed OK, else the failure of the lowest
// failing rank with its message prefixed "rank r: " (once; a communicator of one rank returns its own
// status unprefixed). Called after each local phase, it lets one rank's error stop all ranks cleanly.
// A rank that cannot reach the others returns its own error.
Status AgreeOnStatus(Communicator& comm, int tag, const Status& mine);

// `size` communicators wired to each other inside this process; hand one to each thread.
std::vector<std::unique_ptr<Communicator>> MakeInProcessCommunicators(int size, std::chrono::milliseconds timeout);

// "60 s", "250 ms": a timeout as error messages print it.
std::string DescribeTimeout(std::chrono::milliseconds timeout);

}  // namespace voxstore
