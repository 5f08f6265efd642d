// RenderPool: the server's render workers, shared fairly between clients. Each client has at most
// one frame waiting; the workers take clients round-robin, one frame at a time each, so a client
// that sends many requests gets no more frames than one that sends few. A newer request from a
// client supersedes its waiting one (dropped unrun) and cancels its running one (through the
// Progress the Renderer takes): no queue of stale frames builds up.
// Thread safety: every method may be called from any thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "voxstore/progress.h"

namespace voxstore::tools::serve {

class RenderPool {
 public:
  struct Job {
    // Renders with `progress` (which cancels when superseded); returns false when it was cancelled.
    std::function<bool(Progress* progress)> run;
    // Called instead of run when a newer job of the client replaced this one before it started.
    std::function<void()> superseded;
  };
  struct Stats {
    uint64_t frames = 0;              // jobs run to the end
    uint64_t superseded_waiting = 0;  // replaced before they started
    uint64_t superseded_running = 0;  // cancelled while rendering
  };

  explicit RenderPool(int workers);
  ~RenderPool();  // Stop()
  // Cancels the running jobs and waits for them; waiting ones are told they were superseded. Idempotent.
  void Stop();
  RenderPool(const RenderPool&) = delete;
  RenderPool& operator=(const RenderPool&) = delete;

  void Submit(uint64_t client, Job job);
  Stats stats() const;

 private:
  struct Client {
    std::unique_ptr<Job> waiting;
    std::shared_ptr<std::atomic<bool>> running_cancel;  // set while one of its jobs renders
  };
  void Work();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<uint64_t, Client> clients_;
  std::deque<uint64_t> turn_;  // clients with a waiting job, in the order they are served
  bool stopping_ = false;
  Stats stats_;
  std::vector<std::thread> workers_;
};

}  // namespace voxstore::tools::serve
