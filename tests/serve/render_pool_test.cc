// RenderPool (tools/serve/render_pool.h): a newer job of a client supersedes its waiting one and
// cancels its running one; clients are served round-robin, one frame at a time each.
#include "tools/serve/render_pool.h"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace voxstore::tools::serve {
namespace {

TEST(RenderPoolTest, NewerJobsSupersedeAndClientsTakeTurns) {
  std::mutex mutex;
  std::vector<std::string> ran, superseded;
  std::promise<void> started, release;
  std::shared_future<void> released = release.get_future().share();
  auto job = [&](std::string name) {
    return RenderPool::Job{
        .run = [&, name](Progress*) {
          std::lock_guard lock(mutex);
          ran.push_back(name);
          return true;
        },
        .superseded = [&, name] {
          std::lock_guard lock(mutex);
          superseded.push_back(name);
        }};
  };
  {
    RenderPool pool(1);
    // Client 9's job holds the one worker until released; it is cancelled by 9's next job.
    pool.Submit(9, {.run = [&](Progress* p) {
                      started.set_value();
                      released.wait();
                      return !p->Cancelled();
                    },
                    .superseded = [] {}});
    started.get_future().wait();
    for (int i = 1; i <= 3; ++i) pool.Submit(1, job(std::string("a") += std::to_string(i)));
    pool.Submit(2, job("b1"));
    pool.Submit(9, job("c1"));
    pool.Submit(2, job("b2"));
    release.set_value();
    while (pool.stats().frames < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const RenderPool::Stats s = pool.stats();
    EXPECT_EQ(s.superseded_waiting, 3u);  // a1, a2, b1
    EXPECT_EQ(s.superseded_running, 1u);  // the blocking job, cancelled by c1
  }
  EXPECT_EQ(superseded, (std::vector<std::string>{"a1", "a2", "b1"}));
  // Turns in the order the clients first asked: 1, 2, then 9 (whose frame was still running).
  EXPECT_EQ(ran, (std::vector<std::string>{"a3", "b2", "c1"}));
}

TEST(RenderPoolTest, WaitingJobsAreSupersededAtShutdown) {
  std::promise<void> started, release;
  std::shared_future<void> released = release.get_future().share();
  int dropped = 0;
  {
    RenderPool pool(1);
    pool.Submit(1, {.run = [&](Progress*) {
                      started.set_value();
                      released.wait();
                      return true;
                    },
                    .superseded = [] {}});
    started.get_future().wait();
    pool.Submit(2, {.run = [](Progress*) { return true; }, .superseded = [&] { ++dropped; }});
    std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      release.set_value();
    }).detach();
  }
  EXPECT_EQ(dropped, 1);
}

}  // namespace
}  // namespace voxstore::tools::serve
