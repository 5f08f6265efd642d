// MakeInProcessCommunicators: ranks as threads of one process, for tests of cluster code. All
// ranks share one mailbox: a FIFO per (source, destination, tag), guarded by one mutex.
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "storage/base/communicator.h"

namespace voxstore {
namespace {

struct Mailbox {
  std::mutex mutex;
  std::condition_variable arrived;
  std::map<std::tuple<int, int, int>, std::deque<std::vector<std::byte>>> queues;  // (from, to, tag)
};

class InProcessCommunicator final : public Communicator {
 public:
  InProcessCommunicator(std::shared_ptr<Mailbox> mailbox, int rank, int size, std::chrono::milliseconds timeout)
      : mailbox_(std::move(mailbox)), rank_(rank), size_(size), timeout_(timeout) {}

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  Status Send(int to, int tag, std::span<const std::byte> bytes) override {
    VOXSTORE_RETURN_IF_ERROR(CheckPeer(to, tag));
    {
      std::lock_guard lock(mailbox_->mutex);
      mailbox_->queues[{rank_, to, tag}].emplace_back(bytes.begin(), bytes.end());
    }
    mailbox_->arrived.notify_all();
    return Status::Ok();
  }

  Result<std::vector<std::byte>> Receive(int from, int tag) override {
    VOXSTORE_RETURN_IF_ERROR(CheckPeer(from, tag));
    std::unique_lock lock(mailbox_->mutex);
    auto& queue = mailbox_->queues[{from, rank_, tag}];
    if (!mailbox_->arrived.wait_for(lock, timeout_, [&] { return !queue.empty(); })) {
      return Status::IOError("rank " + std::to_string(rank_) + ": no message from rank " + std::to_string(from) +
                             " (tag " + std::to_string(tag) + ") within " + DescribeTimeout(timeout_));
    }
    std::vector<std::byte> bytes = std::move(queue.front());
    queue.pop_front();
    return bytes;
  }

 private:
  Status CheckPeer(int peer, int tag) const {
    if (peer < 0 || peer >= size_ || peer == rank_ || tag < 0) {
      return Status::InvalidArgument("rank " + std::to_string(rank_) + ": bad peer " + std::to_string(peer) +
                                     " or tag " + std::to_string(tag) + " (ranks 0.." + std::to_string(size_ - 1) +
                                     ")");
    }
    return Status::Ok();
  }

  std::shared_ptr<Mailbox> mailbox_;
  int rank_, size_;
  std::chrono::milliseconds timeout_;
};

}  // namespace

std::vector<std::unique_ptr<Communicator>> MakeInProcessCommunicators(int size, std::chrono::milliseconds timeout) {
  auto mailbox = std::make_shared<Mailbox>();
  std::vector<std::unique_ptr<Communicator>> ranks;
  for (int r = 0; r < size; ++r) ranks.push_back(std::make_unique<InProcessCommunicator>(mailbox, r, size, timeout));
  return ranks;
}

}  // namespace voxstore
