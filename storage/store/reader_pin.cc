#include "storage/store/reader_pin.h"

#include <unistd.h>

#include <atomic>

namespace voxstore {
namespace {

// A name no other pin of this or another live process has: pids are unique among live processes.
std::string UniqueSuffix() {
  static std::atomic<uint64_t> next{0};
  return std::to_string(::getpid()) + "-" + std::to_string(next.fetch_add(1));
}

// The step directory a pin file's name `name` ("t000003-000002.123-4") names.
std::string PinnedDirectory(const std::string& name) { return name.substr(0, name.find('.')); }

}  // namespace

Result<std::unique_ptr<ReaderPin>> ReaderPin::Acquire(FileSystem* fs, const std::string& store_dir,
                                                      const std::string& step_directory) {
  const std::string dir = JoinPath(store_dir, kReaderPinDirName);
  VOXSTORE_RETURN_IF_ERROR(fs->CreateDirs(dir));
  for (;;) {
    const std::string path = JoinPath(dir, step_directory + "." + UniqueSuffix());
    VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<FileLock> lock, fs->LockFile(path));
    // A writer sweeping stale pins may have taken the lock between the file's creation and ours,
    // and removed the file: then this lock guards nothing, and a new name is taken.
    if (fs->FileExists(path)) return std::unique_ptr<ReaderPin>(new ReaderPin(fs, path, std::move(lock)));
  }
}

ReaderPin::ReaderPin(FileSystem* fs, std::string path, std::unique_ptr<FileLock> lock)
    : fs_(fs), path_(std::move(path)), lock_(std::move(lock)) {}

ReaderPin::~ReaderPin() {
  (void)fs_->RemoveFile(path_);  // before the unlock, so no writer sees it stale
  lock_.reset();
}

bool HasLiveReaders(FileSystem* fs, const std::string& store_dir, const std::string& step_directory) {
  const std::string dir = JoinPath(store_dir, kReaderPinDirName);
  if (!fs->IsDirectory(dir)) return false;
  auto names = fs->ListDir(dir);
  if (!names.ok()) return true;  // unknown: keep the directory (a later writer retries)
  bool live = false;
  for (const std::string& name : *names) {
    const std::string pinned = PinnedDirectory(name);
    if (pinned != step_directory && fs->IsDirectory(JoinPath(store_dir, pinned))) continue;
    const std::string path = JoinPath(dir, name);
    auto lock = fs->TryLockFile(path);
    if (!lock.ok() || *lock == nullptr) {
      live = live || pinned == step_directory;
      continue;
    }
    (void)fs->RemoveFile(path);  // stale: its reader is gone; removed while locked (see Acquire)
  }
  return live;
}

}  // namespace voxstore
