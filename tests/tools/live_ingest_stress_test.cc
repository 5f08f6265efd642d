// Readers stay consistent under a live ingest (storage/store/catalog.h's publish protocol; issue
// 18): a writer replaces time steps 0 and 1 in turn with real `voxstore ingest` processes, each
// time with the one of two volumes the step does not hold, while three reader threads keep
// `voxstore query`, `extract` and `render` processes (each with two threads) running on both steps.
// Every answer must equal one of the two volumes' references, computed first on private stores:
// never a mix, a checksum error or a missing file. Step 1 is published by the writer's first pass;
// until then a read of it must fail in one line. The second test SIGKILLs the writer at random
// points and checks the store after each kill. VOXSTORE_STRESS_SECONDS sets how long the readers run
// in each test (default 25 s, so each test stays under about a minute; the run is 60 s).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "tests/support/child_process.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

using Clock = std::chrono::steady_clock;
enum Op { kQuery, kExtract, kRender, kOps };
constexpr std::array<const char*, kOps> kOpNames = {"query", "extract", "render"};

Clock::duration StressDuration() {
  const char* s = std::getenv("VOXSTORE_STRESS_SECONDS");
  return std::chrono::seconds(s != nullptr ? std::atoi(s) : 25);
}

// What a read printed or wrote: the triangle and vertex counts, the box's bytes or the image's bytes
// (same binary, same data: a reference is reproduced exactly); the log when it failed.
struct Answer {
  int rc = 0;
  std::string text;
};

// The step's directory as catalog.json lists it now ("" when it is not published).
std::string StepDirectory(const std::string& store, int64_t t) {
  const auto j = nlohmann::json::parse(testing::Slurp(store + "/catalog.json"), nullptr, false);
  if (j.is_discarded() || !j.contains("timesteps")) return "unreadable catalog.json";
  for (const auto& step : j["timesteps"]) {
    if (step.value("timestep", int64_t{-1}) == t) return step.value("directory", std::string("?"));
  }
  return "";
}

class LiveIngestStressTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int v = 0; v < 2; ++v) {
      const std::string raw = dir_.File("v" + std::to_string(v) + ".raw");
      std::string log;
      ASSERT_EQ(testing::RunCommand(bin_ + " synth --kind noise --dims 48,44,40 --seed " +
                                        std::to_string(v + 1) + " --out " + raw,
                                    &log),
                0)
          << log;
      inputs_[v] = dir_.File("v" + std::to_string(v) + ".nhdr");
      const std::string ref = dir_.File("ref" + std::to_string(v));
      const auto start = Clock::now();
      ASSERT_EQ(Ingest(ref, 0, v), 0);
      ingest_time_ = Clock::now() - start;
      for (int op = 0; op < kOps; ++op) {
        const Answer a = Read(ref, 0, Op(op), "ref");
        ASSERT_EQ(a.rc, 0) << kOpNames[op] << ": " << a.text;
        refs_[v][op] = a.text;
      }
    }
    for (int op = 0; op < kOps; ++op)
      ASSERT_NE(refs_[0][op], refs_[1][op]) << kOpNames[op] << " cannot tell the volumes apart";
    ASSERT_EQ(Ingest(store_, 0, 0), 0);
    holds_ = {0, -1};
  }

  std::vector<std::string> IngestArgs(const std::string& store, int64_t t, int v) const {
    return {bin_,  "ingest",     "--input",         inputs_[v],  "--store",
            store, "--timestep", std::to_string(t), "--threads", "1"};
  }
  int Ingest(const std::string& store, int64_t t, int v) {
    std::string out;
    const int rc = testing::Run(IngestArgs(store, t, v), dir_.File("ingest.log"), &out);
    EXPECT_EQ(rc, 0) << "ingest of step " << t << ": " << out;
    return rc;
  }

  // Runs one read of step t; `tag` keeps the files of concurrent readers apart.
  Answer Read(const std::string& store, int64_t t, Op op, const std::string& tag) const {
    const std::string log = dir_.File(tag + ".log"), out = dir_.File(tag + (op == kRender ? ".png" : ".raw"));
    std::remove(out.c_str());
    const std::string ts = std::to_string(t);
    std::vector<std::string> args;
    if (op == kQuery)
      args = {bin_,    "query", "--store",   store, "--timestep", ts,
              "--iso", "127.5", "--threads", "2",   "--json"};
    if (op == kExtract)
      args = {bin_, "extract", "--store", store, "--timestep", ts, "--box", "5,3,2:37,40,33", "--out", out};
    if (op == kRender) {
      args = {bin_,     "render", "--store", store,   "--timestep", ts,  "--iso", "127.5",
              "--view", "far",    "--size",  "40x32", "--threads",  "2", "--out", out};
    }
    Answer a;
    a.rc = testing::Run(args, log, &a.text);
    if (a.rc != 0) return a;
    if (op == kQuery) {
      const auto j = nlohmann::json::parse(a.text, nullptr, false);
      if (j.is_discarded() || !j.contains("triangles")) return {1, "not one JSON line: " + a.text};
      a.text = j["triangles"].dump() + " triangles, " + j["vertices"].dump() + " vertices";
    } else {
      a.text = testing::Slurp(out);
    }
    return a;
  }

  // One reader thread: alternates steps 0 and 1 and cycles through the three reads until `end`.
  void ReadUntil(int id, Clock::time_point end) {
    for (int n = 0; Clock::now() < end; ++n) {
      const int64_t t = n % 2;
      const Op op = Op((id + n / 2) % kOps);
      const std::string before = StepDirectory(store_, t);
      const Answer a = Read(store_, t, op, "reader" + std::to_string(id));
      const std::string after = StepDirectory(store_, t);
      std::string problem;
      if (a.rc == 0) {
        if (a.text != refs_[0][op] && a.text != refs_[1][op]) problem = "the answer is neither volume's";
      } else if (!before.empty()) {
        problem = "failed: " + a.text;
      } else if (a.rc < 0 || std::count(a.text.begin(), a.text.end(), '\n') != 1) {
        problem = "of the unpublished step gave no one-line error: " + a.text;
      }
      std::lock_guard<std::mutex> lock(mu_);
      ++reads_;
      if (!before.empty() && before != after) ++overlapping_;
      if (!problem.empty())
        failures_.push_back(std::string(kOpNames[op]) + " of step " + std::to_string(t) + " " + problem);
    }
  }

  // Runs `writer` beside three readers for the stress duration, then checks the readers' tally.
  template <typename Writer>
  void RunWithReaders(Writer writer) {
    const Clock::time_point end = Clock::now() + StressDuration();
    std::vector<std::thread> readers;
    for (int id = 0; id < 3; ++id) readers.emplace_back([this, id, end] { ReadUntil(id, end); });
    while (Clock::now() < end && !HasFatalFailure()) writer();
    for (auto& r : readers) r.join();
    std::printf("%d reads (%d overlapped a replace of their step), %d replaces\n", reads_, overlapping_,
                replaces_);
    RecordProperty("reads", reads_);
    RecordProperty("overlapping_reads", overlapping_);
    EXPECT_TRUE(failures_.empty()) << failures_.size() << " bad reads, the first: " << failures_.front();
  }

  // The step the writer replaces next and the volume it gets (the one the step does not hold).
  int64_t NextStep() const { return replaces_ % 2; }
  int NextVolume() const { return holds_[NextStep()] == 0 ? 1 : 0; }

  // catalog.json, catalog.lock, readers/ (the readers' pins) and the published step directories;
  // while readers run, also replaced generations that a reader still pinned when they were replaced
  // (docs/store_format.md, "Readers"), told from a killed writer's directory by having no
  // writer.lock. With `readers_running` false: none of those, and no pin left.
  void ExpectOnlyPublished(bool readers_running = true) {
    std::vector<std::string> want = {"catalog.json", "catalog.lock", "readers"};
    for (int64_t t = 0; t < 2; ++t) {
      if (const std::string d = StepDirectory(store_, t); !d.empty()) want.push_back(d);
    }
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(store_)) {
      const std::string name = e.path().filename();
      const bool kept_for_a_reader = readers_running && name[0] == 't' && std::find(want.begin(), want.end(), name) == want.end() &&
                                     !std::filesystem::exists(e.path() / "writer.lock");
      if (!kept_for_a_reader) names.push_back(name);
    }
    if (!readers_running) {
      EXPECT_TRUE(std::filesystem::is_empty(store_ + "/readers")) << "a pin outlived its reader";
    }
    std::sort(want.begin(), want.end());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, want);
  }

  testing::ScratchDir dir_;
  const std::string bin_ = testing::VoxstoreBinary();
  const std::string store_ = dir_.File("store");
  std::array<std::string, 2> inputs_;
  std::array<std::array<std::string, kOps>, 2> refs_;  // [volume][op]
  Clock::duration ingest_time_{};
  std::array<int, 2> holds_{};  // the volume each step holds; -1: unpublished
  int replaces_ = 0;
  std::mutex mu_;  // guards the tally below
  int reads_ = 0, overlapping_ = 0;
  std::vector<std::string> failures_;
};

TEST_F(LiveIngestStressTest, ReadersSeeTheOldOrTheNewStepNeverAMix) {
  RunWithReaders([&] {
    const int64_t t = NextStep();
    const int v = NextVolume();
    ASSERT_EQ(Ingest(store_, t, v), 0);
    holds_[t] = v;
    ++replaces_;
  });
  EXPECT_GT(overlapping_, 0) << "no read overlapped a replace: nothing was tested";
}

TEST_F(LiveIngestStressTest, AWriterKilledAtRandomPointsLeavesEveryStepReadable) {
  std::mt19937 rng(18);
  const auto max_us = std::chrono::duration_cast<std::chrono::microseconds>(ingest_time_).count() * 3 / 2;
  int kills = 0;
  RunWithReaders([&] {
    const int64_t t = NextStep();
    const int v = NextVolume();
    const pid_t pid = testing::Spawn(IngestArgs(store_, t, v), dir_.File("killed.log"));
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(
        std::chrono::microseconds(std::uniform_int_distribution<int64_t>(0, max_us)(rng)));
    kill(pid, SIGKILL);
    const int rc = testing::Wait(pid);
    ASSERT_TRUE(rc == -SIGKILL || rc == 0) << "ingest: " << testing::Slurp(dir_.File("killed.log"));
    if (rc == -SIGKILL) ++kills;
    std::string out;
    ASSERT_EQ(testing::RunCommand(bin_ + " info --verify --store " + store_, &out), 0) << out;
    for (int64_t s = 0; s < 2; ++s) {
      if (StepDirectory(store_, s).empty()) continue;
      for (int op = 0; op < kOps; ++op) {
        const Answer a = Read(store_, s, Op(op), "after-kill");
        ASSERT_EQ(a.rc, 0) << kOpNames[op] << " of step " << s << " after a kill: " << a.text;
        EXPECT_TRUE(a.text == refs_[0][op] || a.text == refs_[1][op]) << kOpNames[op] << " of step " << s;
      }
    }
    ASSERT_EQ(Ingest(store_, t, v), 0) << "the ingest after a kill";
    holds_[t] = v;
    ++replaces_;
    ExpectOnlyPublished();  // the killed writer's directory is gone
  });
  std::printf("%d writers killed\n", kills);
  RecordProperty("kills", kills);
  EXPECT_GT(kills, 0) << "every writer finished before its kill";
  // With the readers gone, the next ingest removes the generations they kept.
  ASSERT_EQ(Ingest(store_, NextStep(), NextVolume()), 0);
  ExpectOnlyPublished(false);
}

}  // namespace
}  // namespace voxstore
