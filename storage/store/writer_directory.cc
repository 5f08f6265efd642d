#include "storage/store/writer_directory.h"

#include <utility>
#include <vector>

namespace voxstore {

Status RemoveTree(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<std::string> names, fs->ListDir(path));
  for (const std::string& name : names) {
    const std::string child = JoinPath(path, name);
    VOXSTORE_RETURN_IF_ERROR(fs->IsDirectory(child) ? RemoveTree(fs, child) : fs->RemoveFile(child));
  }
  return fs->RemoveDir(path);
}

Result<std::optional<WriterDirectory>> WriterDirectory::CreateNew(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(bool created, fs->CreateNewDir(path));
  if (!created) return std::optional<WriterDirectory>();
  auto lock = fs->LockFile(JoinPath(path, kWriterLockFileName));
  if (!lock.ok()) {
    (void)RemoveTree(fs, path);
    return lock.status();
  }
  return std::optional<WriterDirectory>(WriterDirectory(fs, path, std::move(*lock)));
}

Result<bool> WriterDirectory::IsAbandoned(FileSystem* fs, const std::string& path) {
  const std::string lock_path = JoinPath(path, kWriterLockFileName);
  if (!fs->FileExists(lock_path)) return true;
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<FileLock> lock, fs->TryLockFile(lock_path));
  return lock != nullptr;
}

WriterDirectory::WriterDirectory(FileSystem* fs, std::string path, std::unique_ptr<FileLock> lock)
    : fs_(fs), path_(std::move(path)), lock_(std::move(lock)) {}

WriterDirectory::WriterDirectory(WriterDirectory&& other) noexcept
    : fs_(other.fs_), path_(std::move(other.path_)), lock_(std::move(other.lock_)) {}

WriterDirectory& WriterDirectory::operator=(WriterDirectory&& other) noexcept {
  if (this != &other) {
    Abandon();
    fs_ = other.fs_;
    path_ = std::move(other.path_);
    lock_ = std::move(other.lock_);
  }
  return *this;
}

WriterDirectory::~WriterDirectory() { Abandon(); }

void WriterDirectory::Keep() {
  if (lock_ == nullptr) return;
  // Unlinked while still locked: nobody can take the lock of this directory in between.
  (void)fs_->RemoveFile(JoinPath(path_, kWriterLockFileName));
  lock_.reset();
}

void WriterDirectory::Abandon() {
  if (lock_ == nullptr) return;
  // The lock is held until everything is gone, so no cleaner removes the tree at the same time.
  (void)RemoveTree(fs_, path_);
  lock_.reset();
}

}  // namespace voxstore
