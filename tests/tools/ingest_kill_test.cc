// A real `voxstore ingest` process killed with SIGKILL at various moments never loses or changes a
// published time step (DESIGN.md, Store; issue: bad input and faults).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "index/step/time_step_ingest.h"
#include "index/step/time_step_reader.h"
#include "storage/store/catalog.h"
#include "storage/store/reader_pin.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

void WriteNoiseVolume(const std::string& path, int64_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint16_t> v(static_cast<size_t>(n * n * n));
  for (auto& x : v) x = static_cast<uint16_t>(rng() % 4096);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), v.size() * 2);
}

// Starts the binary with `args`; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (freopen("/dev/null", "w", stdout) == nullptr) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

TEST(IngestKillTest, KeepsPublishedStepsWhenIngestIsKilled) {
  testing::ScratchDir dir;
  const std::string store = dir.File("store");
  const std::string bin = testing::VoxstoreBinary();
  const int64_t n = 160;
  const std::string a = dir.File("a_160x160x160_uint16.raw"), b = dir.File("b_160x160x160_uint16.raw");
  WriteNoiseVolume(a, n, 1);
  WriteNoiseVolume(b, n, 2);
  std::string out;
  ASSERT_EQ(testing::RunCommand(bin + " ingest --input " + a + " --store " + store + " --timestep 0", &out), 0) << out;
  auto bricks_of = [&](int64_t t) -> std::string {
    auto catalog = Catalog::Open(DefaultFileSystem(), store);
    EXPECT_TRUE(catalog.ok()) << catalog.status().message();
    auto entry = catalog->Find(t);
    if (!entry) return "";
    auto bytes = ReadFileToString(DefaultFileSystem(), JoinPath(catalog->StepPath(*entry), index::kBricksFileName));
    EXPECT_TRUE(bytes.ok());
    return bytes.ok() ? *bytes : "";
  };
  const std::string published = bricks_of(0);
  ASSERT_FALSE(published.empty());
  // What step 0 holds once a replacement with `b` is published (a kill may land after the publish).
  const std::string other_store = dir.File("other");
  ASSERT_EQ(testing::RunCommand(bin + " ingest --input " + b + " --store " + other_store, &out), 0) << out;
  std::string replaced;
  {
    auto catalog = Catalog::Open(DefaultFileSystem(), other_store);
    ASSERT_TRUE(catalog.ok());
    auto bytes = ReadFileToString(DefaultFileSystem(), JoinPath(catalog->StepPath(*catalog->Find(0)), index::kBricksFileName));
    ASSERT_TRUE(bytes.ok());
    replaced = *bytes;
  }

  // Kill a replacing ingest of step 0 and an ingest of step 1 at increasing delays.
  int killed = 0;
  for (int delay_ms : {5, 20, 60, 120, 250, 400}) {
    for (int64_t t : {0, 1}) {
      const pid_t pid = Spawn({bin, "ingest", "--input", b, "--store", store, "--timestep", std::to_string(t),
                               "--memory-budget", "64M"});
      ASSERT_GT(pid, 0) << "fork failed";
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      killed += kill(pid, SIGKILL) == 0;
      int status = 0;
      waitpid(pid, &status, 0);
      auto catalog = Catalog::Open(DefaultFileSystem(), store);
      ASSERT_TRUE(catalog.ok()) << catalog.status().message();
      for (int64_t s : catalog->timesteps()) {
        auto step = index::OpenTimeStep(DefaultFileSystem(), *catalog, s);
        ASSERT_TRUE(step.ok()) << "after kill at " << delay_ms << " ms: " << step.status().message();
        EXPECT_TRUE(step->bricks->VerifyAll().ok());
      }
      // Step 0 is either the original or, when a replacement got as far as publishing, all of it.
      const std::string now = bricks_of(0);
      const bool original = now == published;
      EXPECT_TRUE(original || (t == 0 && now == replaced)) << "step 0 changed after a kill at " << delay_ms << " ms";
      if (!original) {  // the replacement was published: restore the original for the next round
        ASSERT_EQ(testing::RunCommand(bin + " ingest --input " + a + " --store " + store + " --timestep 0", &out), 0);
      }
    }
  }
  EXPECT_GT(killed, 0);
  // The next ingest cleans up what the killed ones left, and info --verify passes.
  ASSERT_EQ(testing::RunCommand(bin + " ingest --input " + b + " --store " + store + " --timestep 1", &out), 0) << out;
  ASSERT_EQ(testing::RunCommand(bin + " info --store " + store + " --verify", &out), 0) << out;
  auto names = DefaultFileSystem()->ListDir(store);
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(names->size(), 5u) << "catalog.json, catalog.lock, readers/ and one directory per published step";
  EXPECT_TRUE(DefaultFileSystem()->ListDir(JoinPath(store, kReaderPinDirName))->empty()) << "a pin outlived its reader";
}

}  // namespace
}  // namespace voxstore
