#include "tools/serve/render_pool.h"

namespace voxstore::tools::serve {

namespace {

// What a running job's Renderer polls: set when the client's next request arrives.
class CancelFlag final : public Progress {
 public:
  explicit CancelFlag(std::shared_ptr<std::atomic<bool>> flag) : flag_(std::move(flag)) {}
  void Start(uint64_t) override {}
  void Advance(uint64_t) override {}
  bool Cancelled() const override { return flag_->load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

}  // namespace

RenderPool::RenderPool(int workers) {
  for (int i = 0; i < std::max(1, workers); ++i) workers_.emplace_back([this] { Work(); });
}

RenderPool::~RenderPool() { Stop(); }

void RenderPool::Stop() {
  std::vector<std::unique_ptr<Job>> dropped;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    for (auto& [id, client] : clients_) {
      if (client.waiting) dropped.push_back(std::move(client.waiting));
      if (client.running_cancel) client.running_cancel->store(true);
    }
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
  for (auto& job : dropped) job->superseded();
  workers_.clear();
}

void RenderPool::Submit(uint64_t client_id, Job job) {
  std::unique_ptr<Job> replaced;
  {
    std::lock_guard lock(mutex_);
    Client& client = clients_[client_id];
    if (client.waiting) {
      replaced = std::move(client.waiting);
      ++stats_.superseded_waiting;
    } else {
      turn_.push_back(client_id);
    }
    client.waiting = std::make_unique<Job>(std::move(job));
    if (client.running_cancel) client.running_cancel->store(true);
  }
  wake_.notify_one();
  if (replaced) replaced->superseded();
}

RenderPool::Stats RenderPool::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void RenderPool::Work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    // A client whose frame is still rendering waits for it (one frame at a time per client).
    auto next = turn_.end();
    wake_.wait(lock, [&] {
      for (next = turn_.begin(); next != turn_.end() && clients_[*next].running_cancel; ++next) {
      }
      return stopping_ || next != turn_.end();
    });
    if (stopping_) return;
    const uint64_t id = *next;
    turn_.erase(next);
    Client& client = clients_[id];
    std::unique_ptr<Job> job = std::move(client.waiting);
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    client.running_cancel = cancel;
    lock.unlock();
    CancelFlag progress(cancel);
    const bool finished = job->run(&progress);
    job.reset();
    lock.lock();
    ++(finished ? stats_.frames : stats_.superseded_running);
    Client& after = clients_[id];
    after.running_cancel.reset();
    if (!after.waiting) clients_.erase(id);
    wake_.notify_all();
  }
}

}  // namespace voxstore::tools::serve
