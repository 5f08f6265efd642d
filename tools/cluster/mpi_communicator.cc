// WorldCommunicator over Open MPI point-to-point messages (MPI_Isend, MPI_Improbe + MPI_Imrecv),
// every wait a poll against a deadline so that no rank waits forever.
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <list>
#include <string>
#include <thread>
#include <vector>

#include "tools/cluster/mpi_world.h"

namespace voxstore::tools {
namespace {

using Clock = std::chrono::steady_clock;

// How a rank waits between polls. For the first 50 ms it only yields the CPU: a large message
// moves in fragments that need both ranks to poll, and a sleep per fragment would dominate the
// transfer. Past that the peer is evidently busy, so it sleeps a little longer each time, up to
// 1 ms, leaving the cores to the other ranks (ranks often outnumber cores).
class Backoff {
 public:
  void Wait() {
    if (Clock::now() - start_ < std::chrono::milliseconds(50)) {
      std::this_thread::yield();
      return;
    }
    std::this_thread::sleep_for(pause_);
    pause_ = std::min(pause_ * 2, std::chrono::microseconds(1000));
  }

 private:
  Clock::time_point start_ = Clock::now();
  std::chrono::microseconds pause_{10};
};

class MpiCommunicator final : public Communicator {
 public:
  MpiCommunicator(int rank, int size, std::chrono::milliseconds timeout)
      : rank_(rank), size_(size), timeout_(timeout) {}

  ~MpiCommunicator() override {
    // Give the last sends their chance to be received; an unreceived one is withdrawn.
    const Clock::time_point deadline = Clock::now() + timeout_;
    Backoff backoff;
    while (CompleteSends() > 0 && Clock::now() < deadline) backoff.Wait();
    for (PendingSend& send : pending_) {
      MPI_Cancel(&send.request);
      MPI_Request_free(&send.request);
    }
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  Status Send(int to, int tag, std::span<const std::byte> bytes) override {
    VOXSTORE_RETURN_IF_ERROR(CheckPeer(to, tag));
    if (bytes.size() > static_cast<size_t>(INT_MAX)) {
      return Status::Unsupported(Who() + ": message of " + std::to_string(bytes.size()) + " bytes to rank " +
                                 std::to_string(to) + " exceeds MPI's 2^31 - 1 byte count");
    }
    PendingSend& send = pending_.emplace_back();
    send.bytes.assign(bytes.begin(), bytes.end());
    if (MPI_Isend(send.bytes.data(), static_cast<int>(send.bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD,
                  &send.request) != MPI_SUCCESS) {
      pending_.pop_back();
      return Status::IOError(Who() + ": MPI_Isend to rank " + std::to_string(to) + " (tag " + std::to_string(tag) +
                             ") failed");
    }
    CompleteSends();
    return Status::Ok();
  }

  Result<std::vector<std::byte>> Receive(int from, int tag) override {
    VOXSTORE_RETURN_IF_ERROR(CheckPeer(from, tag));
    const Clock::time_point deadline = Clock::now() + timeout_;
    Backoff backoff;
    MPI_Message message;
    MPI_Status status;
    for (;;) {
      int found = 0;
      MPI_Improbe(from, tag, MPI_COMM_WORLD, &found, &message, &status);
      CompleteSends();
      if (found) break;
      if (Clock::now() >= deadline) return Timeout(from, tag);
      backoff.Wait();
    }
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    std::vector<std::byte> bytes(static_cast<size_t>(count));
    MPI_Request request;
    MPI_Imrecv(bytes.data(), count, MPI_BYTE, &message, &request);
    for (;;) {
      int done = 0;
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      CompleteSends();
      if (done) return bytes;
      if (Clock::now() >= deadline) {
        MPI_Cancel(&request);
        MPI_Request_free(&request);
        return Timeout(from, tag);
      }
      backoff.Wait();
    }
  }

 private:
  struct PendingSend {
    std::vector<std::byte> bytes;  // owned until MPI is done with them
    MPI_Request request = MPI_REQUEST_NULL;
  };

  // Retires the sends MPI has finished; returns how many are still in flight.
  size_t CompleteSends() {
    pending_.remove_if([](PendingSend& send) {
      int done = 0;
      MPI_Test(&send.request, &done, MPI_STATUS_IGNORE);
      return done != 0;
    });
    return pending_.size();
  }

  std::string Who() const { return "rank " + std::to_string(rank_); }

  Status Timeout(int from, int tag) const {
    return Status::IOError(Who() + ": no message from rank " + std::to_string(from) + " (tag " +
                           std::to_string(tag) + ") within " + DescribeTimeout(timeout_));
  }

  Status CheckPeer(int peer, int tag) const {
    if (peer < 0 || peer >= size_ || peer == rank_ || tag < 0) {
      return Status::InvalidArgument(Who() + ": bad peer " + std::to_string(peer) + " or tag " + std::to_string(tag) +
                                     " (ranks 0.." + std::to_string(size_ - 1) + ")");
    }
    return Status::Ok();
  }

  int rank_, size_;
  std::chrono::milliseconds timeout_;
  std::list<PendingSend> pending_;  // a list: the buffers stay put while MPI reads them
};

}  // namespace

std::unique_ptr<Communicator> WorldCommunicator(std::chrono::milliseconds timeout) {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (!initialized || finalized) return nullptr;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return std::make_unique<MpiCommunicator>(rank, size, timeout);
}

}  // namespace voxstore::tools
