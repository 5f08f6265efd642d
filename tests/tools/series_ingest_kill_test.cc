// A real `voxstore ingest --timesteps` process killed with SIGKILL in the middle of a series keeps
// every step it published, and the same command with --resume ingests only the rest: afterwards
// every step equals its file and the store verifies (tools/series_ingest.h; Store durability).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "tests/support/test_support.h"
#include "voxstore/store.h"

namespace voxstore {
namespace {

constexpr int64_t kN = 128;
constexpr int64_t kSteps = 16;

std::string NoiseVolume(uint32_t seed) {
  std::mt19937 rng(seed);
  std::string bytes(static_cast<size_t>(kN * kN * kN * 2), '\0');
  for (size_t i = 0; i < bytes.size(); i += 2) {
    const uint16_t v = static_cast<uint16_t>(rng() % 4096);
    bytes[i] = static_cast<char>(v & 0xff);
    bytes[i + 1] = static_cast<char>(v >> 8);
  }
  return bytes;
}

std::vector<int64_t> Published(const std::string& store) {
  auto opened = Store::Open(store);
  if (!opened.ok()) return {};
  auto steps = (*opened)->Timesteps();
  return steps.ok() ? *steps : std::vector<int64_t>{};
}

std::string ReadStep(const std::string& store, int64_t t) {
  auto step = Store::Open(store).value()->OpenStep(t);
  EXPECT_TRUE(step.ok()) << step.status().message();
  if (!step.ok()) return "";
  auto box = (*step)->ReadBox(VoxelBox{{0, 0, 0}, {kN, kN, kN}});
  EXPECT_TRUE(box.ok()) << box.status().message();
  std::string out(static_cast<size_t>((*box)->info().TotalBytes()), '\0');
  EXPECT_TRUE((*box)->ReadSlices(0, kN, out.data()).ok());
  return out;
}

TEST(SeriesIngestKillTest, ResumeAfterAKillIngestsOnlyTheRestAndLosesNothing) {
  testing::ScratchDir dir;
  const std::string store = dir.File("store");
  const std::string bin = testing::VoxstoreBinary();
  const std::string pattern = dir.File("step_%02d_128x128x128_uint16.raw");
  std::vector<std::string> data;
  for (int64_t t = 0; t < kSteps; ++t) {
    data.push_back(NoiseVolume(static_cast<uint32_t>(t) + 1));
    char name[64];
    std::snprintf(name, sizeof(name), "step_%02d_128x128x128_uint16.raw", static_cast<int>(t));
    std::ofstream(dir.File(name), std::ios::binary)
        .write(data.back().data(), static_cast<std::streamsize>(data.back().size()));
  }
  const std::vector<std::string> args = {
      bin,         "ingest", "--store",     store,
      "--input",   pattern,  "--timesteps", "0:" + std::to_string(kSteps - 1),
      "--threads", "1"};
  const pid_t pid = fork();
  ASSERT_GE(pid, 0) << "fork failed";
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (freopen("/dev/null", "w", stdout) == nullptr) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  // Kill it once two steps are published, while it is still running.
  bool running = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (Published(store).size() < 2 && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      running = false;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(running) << "the series ingest ended before it could be killed";
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));

  const std::vector<int64_t> kept = Published(store);
  ASSERT_GE(kept.size(), 2u);
  ASSERT_LT(kept.size(), static_cast<size_t>(kSteps)) << "the kill came after the last step";
  for (size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(kept[i], static_cast<int64_t>(i)) << "steps are published in order";
    EXPECT_EQ(ReadStep(store, kept[i]), data[static_cast<size_t>(kept[i])]) << "step " << kept[i];
  }

  std::string out;
  std::string resume;
  for (size_t i = 1; i < args.size(); ++i) resume += args[i] + " ";
  ASSERT_EQ(testing::RunCommand(bin + " " + resume + "--resume --json", &out), 0) << out;
  std::string skipped = "\"skipped\":[";
  for (size_t i = 0; i < kept.size(); ++i) skipped += std::string(i ? "," : "") + std::to_string(kept[i]);
  EXPECT_NE(out.find(skipped + "]"), std::string::npos) << out;
  ASSERT_EQ(Published(store).size(), static_cast<size_t>(kSteps));
  for (int64_t t = 0; t < kSteps; ++t)
    EXPECT_EQ(ReadStep(store, t), data[static_cast<size_t>(t)]) << "step " << t;
  ASSERT_EQ(testing::RunCommand(bin + " info --store " + store + " --verify", &out), 0) << out;
  auto names = DefaultFileSystem()->ListDir(store);
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(names->size(), static_cast<size_t>(kSteps) + 3)
      << "catalog.json, catalog.lock, readers/ and one directory per step: the killed step's files are gone";
}

}  // namespace
}  // namespace voxstore
