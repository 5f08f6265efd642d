// Real `voxstore ingest` processes writing one store at once (storage/store/catalog.h, "Several
// processes may write one store"): parallel ingests of different steps all land, two ingests of one
// step leave one consistent step, a SIGKILLed writer's directory is removed by the next ingest, and
// locks held by killed processes never block. Polling below waits for states, never for durations.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "index/step/time_step_ingest.h"
#include "index/step/time_step_reader.h"
#include "storage/store/catalog.h"
#include "storage/store/reader_pin.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

FileSystem* Fs() { return DefaultFileSystem(); }

// Starts the binary with `args`, stdout and stderr going to `log`; returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (freopen(log.c_str(), "w", stdout) == nullptr || dup2(fileno(stdout), 2) < 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Exit status of a finished child; -signal when it was killed.
int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

class ConcurrentIngestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int seed = 1; seed <= 3; ++seed) {
      const std::string out = dir_.File(std::string("v") + std::to_string(seed) + ".raw");
      std::string log;
      ASSERT_EQ(testing::RunCommand(bin_ + " synth --kind noise --dims 40,36,34 --type uint16 --seed " +
                                        std::to_string(seed) + " --out " + out, &log), 0) << log;
      inputs_.push_back(dir_.File(std::string("v") + std::to_string(seed) + ".nhdr"));
    }
  }
  std::vector<std::string> Ingest(const std::string& store, int64_t t, const std::string& input) const {
    return {bin_, "ingest", "--input", input, "--store", store, "--timestep", std::to_string(t), "--threads", "1"};
  }
  // Runs the ingests at once; every one must succeed and print no error.
  void RunAtOnce(const std::vector<std::vector<std::string>>& commands) {
    std::vector<pid_t> pids;
    for (size_t i = 0; i < commands.size(); ++i) pids.push_back(Spawn(commands[i], dir_.File(std::string("log") + std::to_string(i))));
    for (size_t i = 0; i < pids.size(); ++i) {
      ASSERT_GT(pids[i], 0);
      const int rc = Wait(pids[i]);
      const std::string log = Slurp(dir_.File(std::string("log") + std::to_string(i)));
      EXPECT_EQ(rc, 0) << "ingest " << i << ": " << log;
      EXPECT_EQ(log.find("error"), std::string::npos) << log;
      EXPECT_EQ(log.find("no such file"), std::string::npos) << log;
    }
  }
  void ExpectVerifies(const std::string& store) {
    std::string out;
    EXPECT_EQ(testing::RunCommand(bin_ + " info --store " + store + " --verify", &out), 0) << out;
  }
  // catalog.json, catalog.lock, the readers' pins (none left: every reader has finished) and
  // exactly the published step directories.
  void ExpectOnlyPublished(const std::string& store) {
    auto catalog = Catalog::Open(Fs(), store);
    ASSERT_TRUE(catalog.ok()) << catalog.status().message();
    std::vector<std::string> want = {kCatalogFileName, kStoreLockFileName};
    const std::string pins = JoinPath(store, kReaderPinDirName);
    if (Fs()->IsDirectory(pins)) {
      want.push_back(kReaderPinDirName);
      EXPECT_TRUE(Fs()->ListDir(pins)->empty()) << pins << ": a pin outlived its reader";
    }
    for (const TimeStepEntry& e : catalog->entries()) want.push_back(e.directory);
    std::sort(want.begin(), want.end());
    std::vector<std::string> names = Fs()->ListDir(store).value();
    names.erase(std::remove_if(names.begin(), names.end(),
                               [](const std::string& n) { return n == "partitions.json" || n.starts_with("part-"); }),
                names.end());
    EXPECT_EQ(names, want) << store;
  }
  std::string Bricks(const std::string& store, int64_t t) {
    auto catalog = Catalog::Open(Fs(), store);
    if (!catalog.ok() || !catalog->Find(t)) return "missing";
    return ReadFileToString(Fs(), JoinPath(catalog->StepPath(*catalog->Find(t)), index::kBricksFileName)).value();
  }

  testing::ScratchDir dir_;
  const std::string bin_ = testing::VoxstoreBinary();
  std::vector<std::string> inputs_;
};

TEST_F(ConcurrentIngestTest, ParallelIngestsOfDifferentStepsAllLand) {
  for (int attempt = 0; attempt < 6; ++attempt) {
    SCOPED_TRACE(std::string("attempt ") + std::to_string(attempt));
    const std::string store = dir_.File(std::string("s") + std::to_string(attempt));
    if (attempt % 2 == 1) {  // odd attempts add to an existing store, even ones create it at once
      RunAtOnce({Ingest(store, 0, inputs_[0])});
    }
    RunAtOnce({Ingest(store, 1, inputs_[0]), Ingest(store, 2, inputs_[1]), Ingest(store, 3, inputs_[2])});
    auto catalog = Catalog::Open(Fs(), store);
    ASSERT_TRUE(catalog.ok()) << catalog.status().message();
    const std::vector<int64_t> want = attempt % 2 ? std::vector<int64_t>{0, 1, 2, 3} : std::vector<int64_t>{1, 2, 3};
    EXPECT_EQ(catalog->timesteps(), want);
    ExpectVerifies(store);
    ExpectOnlyPublished(store);
  }
}

TEST_F(ConcurrentIngestTest, ParallelIngestsOfOneStepLeaveOneOfThem) {
  const std::string ref1 = dir_.File("ref1"), ref2 = dir_.File("ref2");
  RunAtOnce({Ingest(ref1, 1, inputs_[0]), Ingest(ref2, 1, inputs_[1])});
  const std::string a = Bricks(ref1, 1), b = Bricks(ref2, 1);
  ASSERT_NE(a, b);
  for (int attempt = 0; attempt < 5; ++attempt) {
    SCOPED_TRACE(std::string("attempt ") + std::to_string(attempt));
    const std::string store = dir_.File(std::string("one") + std::to_string(attempt));
    RunAtOnce({Ingest(store, 1, inputs_[0]), Ingest(store, 1, inputs_[1])});
    const std::string now = Bricks(store, 1);
    EXPECT_TRUE(now == a || now == b) << "step 1 is neither input's";
    ExpectVerifies(store);
    ExpectOnlyPublished(store);
  }
}

TEST_F(ConcurrentIngestTest, ParallelIngestsIntoAPartitionedStoreAllLand) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    SCOPED_TRACE(std::string("attempt ") + std::to_string(attempt));
    const std::string store = dir_.File(std::string("p") + std::to_string(attempt));
    auto partitioned = [&](int64_t t, const std::string& input) {
      std::vector<std::string> args = Ingest(store, t, input);
      args.insert(args.end(), {"--partitions", "2"});
      return args;
    };
    RunAtOnce({partitioned(1, inputs_[0]), partitioned(2, inputs_[1]), partitioned(2, inputs_[2])});
    for (const std::string& s : {store, store + "/part-000", store + "/part-001"}) {
      auto catalog = Catalog::Open(Fs(), s);
      ASSERT_TRUE(catalog.ok()) << catalog.status().message();
      EXPECT_EQ(catalog->timesteps(), (std::vector<int64_t>{1, 2})) << s;
      ExpectOnlyPublished(s);
    }
    ExpectVerifies(store);  // also checks that every partition carries the top entry's token
  }
}

// The first unpublished directory of step `t` that holds `file`, or "".
std::string WaitForStepFile(const std::string& store, int64_t t, const std::string& file, pid_t writer) {
  const std::string prefix = StepDirectoryName(t, 0).substr(0, 8);  // "t000001-"
  for (;;) {
    auto names = Fs()->ListDir(store);
    if (names.ok()) {
      for (const std::string& n : *names) {
        if (n.starts_with(prefix) && Fs()->FileExists(JoinPath(JoinPath(store, n), file))) return n;
      }
    }
    if (waitpid(writer, nullptr, WNOHANG) == writer) return "";  // finished (or died) first
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST_F(ConcurrentIngestTest, AKilledWritersDirectoryIsRemovedAndItsLocksDoNotBlock) {
  const std::string store = dir_.File("k");
  RunAtOnce({Ingest(store, 0, inputs_[0])});
  const std::string published = Bricks(store, 0);
  std::string stale;
  for (int attempt = 0; attempt < 10 && stale.empty(); ++attempt) {
    const pid_t pid = Spawn(Ingest(store, 1, inputs_[1]), dir_.File("killed.log"));
    ASSERT_GT(pid, 0);
    stale = WaitForStepFile(store, 1, kWriterLockFileName, pid);
    if (stale.empty()) continue;  // it finished before it could be caught; try again
    kill(pid, SIGKILL);
    EXPECT_EQ(Wait(pid), -SIGKILL);
  }
  ASSERT_FALSE(stale.empty()) << "no ingest was caught holding its step directory";
  // The store reads as before; the dead writer's lock can be taken.
  ASSERT_TRUE(Fs()->IsDirectory(JoinPath(store, stale)));
  EXPECT_EQ(Bricks(store, 0), published);
  auto lock = Fs()->TryLockFile(JoinPath(JoinPath(store, stale), kWriterLockFileName));
  ASSERT_TRUE(lock.ok());
  EXPECT_NE(*lock, nullptr) << "a killed writer's directory lock is still held";
  lock->reset();

  // A process killed while holding the store lock does not block the next ingest either.
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t holder = fork();
  ASSERT_GE(holder, 0);
  if (holder == 0) {
    auto catalog = Catalog::Open(Fs(), store);
    auto held = catalog.ok() ? catalog->LockStore() : Result<StoreLock>(catalog.status());
    const char c = held.ok() ? 'y' : 'n';
    if (write(ready[1], &c, 1) != 1) _exit(1);
    for (;;) pause();
  }
  close(ready[1]);
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  close(ready[0]);
  ASSERT_EQ(c, 'y');
  kill(holder, SIGKILL);
  EXPECT_EQ(Wait(holder), -SIGKILL);

  RunAtOnce({Ingest(store, 2, inputs_[2])});
  EXPECT_FALSE(Fs()->IsDirectory(JoinPath(store, stale))) << "the killed writer's directory was not removed";
  EXPECT_EQ(Bricks(store, 0), published);
  ExpectVerifies(store);
  ExpectOnlyPublished(store);
}

TEST_F(ConcurrentIngestTest, AWriterKilledWhileWaitingToPublishLeavesAReadableStore) {
  const std::string store = dir_.File("w");
  RunAtOnce({Ingest(store, 0, inputs_[0])});
  const std::string published = Bricks(store, 0);
  std::vector<std::string> args = Ingest(store, 1, inputs_[1]);
  const pid_t pid = Spawn(args, dir_.File("waiting.log"));
  ASSERT_GT(pid, 0);
  std::optional<StoreLock> held;
  {
    const std::string step = WaitForStepFile(store, 1, kWriterLockFileName, pid);
    ASSERT_FALSE(step.empty()) << Slurp(dir_.File("waiting.log"));
    auto catalog = Catalog::Open(Fs(), store);
    ASSERT_TRUE(catalog.ok());
    auto lock = catalog->LockStore();  // the writer's publish now waits for this lock
    ASSERT_TRUE(lock.ok());
    held = std::move(*lock);
    ASSERT_EQ(WaitForStepFile(store, 1, index::kIndexFileName, pid), step);
  }
  kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), -SIGKILL);
  held.reset();
  EXPECT_EQ(Catalog::Open(Fs(), store)->timesteps(), (std::vector<int64_t>{0}));
  EXPECT_EQ(Bricks(store, 0), published);
  ExpectVerifies(store);
  RunAtOnce({Ingest(store, 1, inputs_[1])});
  ExpectVerifies(store);
  ExpectOnlyPublished(store);
}

}  // namespace
}  // namespace voxstore
