// ThreadTeam: runs one function on a fixed number of threads and keeps the first error any of them
// returns; failed() lets the others stop early. Used by the casters' Phase II.
// Thread safety: Run() is called from one thread; failed() from the team's threads.
#pragma once

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "voxstore/status.h"

namespace voxstore::render {

class ThreadTeam {
 public:
  // Runs fn(t) for t in [0, threads) on `threads` threads; returns the first error reported.
  template <typename Fn>
  Status Run(int threads, Fn&& fn) {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        Status s = fn(t);
        if (!s.ok()) Fail(std::move(s));
      });
    }
    for (auto& th : pool) th.join();
    return first_error_;
  }
  bool failed() const { return failed_.load(std::memory_order_relaxed); }

 private:
  void Fail(Status s) {
    std::lock_guard<std::mutex> lock(mu_);
    if (first_error_.ok()) first_error_ = std::move(s);
    failed_ = true;
  }
  std::mutex mu_;
  Status first_error_;
  std::atomic<bool> failed_{false};
};

}  // namespace voxstore::render
