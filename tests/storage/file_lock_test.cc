// FileSystem::LockFile / TryLockFile on the POSIX and in-memory file systems: exclusive between
// holders (in one process too), released on destruction, and — POSIX — released by the kernel
// when the holding process is killed, so a dead writer never blocks a store.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "voxstore/file_system.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

void ExpectExclusive(FileSystem* fs, const std::string& path) {
  auto held = fs->LockFile(path);
  ASSERT_TRUE(held.ok()) << held.status().message();
  ASSERT_NE(*held, nullptr);
  EXPECT_TRUE(fs->FileExists(path));  // created when missing
  auto other = fs->TryLockFile(path);
  ASSERT_TRUE(other.ok()) << other.status().message();
  EXPECT_EQ(*other, nullptr) << "a second holder got a held lock";
  held->reset();
  auto again = fs->TryLockFile(path);
  ASSERT_TRUE(again.ok());
  EXPECT_NE(*again, nullptr) << "a released lock could not be taken";
}

TEST(FileLockTest, IsExclusiveAndReleasedOnDestructionInMemory) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  ExpectExclusive(fs.get(), "/s/catalog.lock");
  EXPECT_EQ(fs->LockFile("/none/x.lock").status().code(), Status::Code::kNotFound);
}

TEST(FileLockTest, IsExclusiveAndReleasedOnDestructionOnPosix) {
  testing::ScratchDir dir;
  ExpectExclusive(DefaultFileSystem(), dir.File("catalog.lock"));
  EXPECT_FALSE(DefaultFileSystem()->LockFile(dir.File("none/x.lock")).ok());
}

TEST(FileLockTest, CreateNewDirIsExclusive) {
  testing::ScratchDir dir;
  auto memory = NewMemoryFileSystem();
  ASSERT_TRUE(memory->CreateDirs("/s").ok());
  for (auto [fs, path] : {std::pair<FileSystem*, std::string>{DefaultFileSystem(), dir.File("t")},
                          std::pair<FileSystem*, std::string>{memory.get(), "/s/t"}}) {
    auto first = fs->CreateNewDir(path);
    ASSERT_TRUE(first.ok()) << first.status().message();
    EXPECT_TRUE(*first);
    auto second = fs->CreateNewDir(path);
    ASSERT_TRUE(second.ok());
    EXPECT_FALSE(*second) << path << " was created twice";
    EXPECT_TRUE(fs->IsDirectory(path));
  }
}

// A child process takes the lock and is killed while holding it: the lock becomes free.
TEST(FileLockTest, AKilledHoldersLockIsReleased) {
  testing::ScratchDir dir;
  const std::string path = dir.File("catalog.lock");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto lock = DefaultFileSystem()->LockFile(path);
    const char c = lock.ok() ? 'y' : 'n';
    if (write(ready[1], &c, 1) != 1) _exit(1);
    for (;;) pause();
  }
  close(ready[1]);
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  close(ready[0]);
  ASSERT_EQ(c, 'y');
  auto blocked = DefaultFileSystem()->TryLockFile(path);
  ASSERT_TRUE(blocked.ok());
  EXPECT_EQ(*blocked, nullptr) << "the child's lock was not held";
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  auto freed = DefaultFileSystem()->LockFile(path);  // would wait forever if the lock were stale
  ASSERT_TRUE(freed.ok());
  EXPECT_NE(*freed, nullptr);
}

}  // namespace
}  // namespace voxstore
