// An in-memory FileSystem for tests: a map from path to shared contents. File locks are a set of
// locked paths (one process: the lock conflicts between holders, like flock on two descriptors).
#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <set>

#include "voxstore/file_system.h"

namespace voxstore {
namespace {

using Contents = std::shared_ptr<std::string>;

class MemoryReadableFile final : public ReadableFile {
 public:
  MemoryReadableFile(std::string path, Contents data) : path_(std::move(path)), data_(std::move(data)) {}
  Result<size_t> ReadAt(uint64_t offset, void* buf, size_t n) const override {
    if (offset >= data_->size()) return size_t{0};
    const size_t count = std::min<uint64_t>(n, data_->size() - offset);
    std::memcpy(buf, data_->data() + offset, count);
    return count;
  }
  uint64_t Size() const override { return data_->size(); }
  const std::string& path() const override { return path_; }

 private:
  std::string path_;
  Contents data_;  // a snapshot: later writers replace the map entry, not these bytes
};

class MemoryFileSystem;

class MemoryWritableFile final : public WritableFile {
 public:
  MemoryWritableFile(MemoryFileSystem* fs, std::string path) : fs_(fs), path_(std::move(path)) {}
  Status Append(const void* data, size_t n) override;
  Status Sync() override { return Status::Ok(); }
  Status Close() override { closed_ = true; return Status::Ok(); }
  uint64_t Size() const override;

 private:
  MemoryFileSystem* fs_;
  std::string path_;
  bool closed_ = false;
};

class MemoryFileLock final : public FileLock {
 public:
  MemoryFileLock(MemoryFileSystem* fs, std::string path) : fs_(fs), path_(std::move(path)) {}
  ~MemoryFileLock() override;
  const std::string& path() const override { return path_; }

 private:
  MemoryFileSystem* fs_;
  std::string path_;
};

class MemoryFileSystem final : public FileSystem {
 public:
  Result<std::unique_ptr<ReadableFile>> NewReadableFile(const std::string& path, const FileOptions&) override {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = files_.find(path);
    if (it == files_.end()) {
      if (dirs_.count(path)) return Status::InvalidArgument(path + ": is not a regular file");
      return Status::NotFound(path + ": no such file or directory");
    }
    return std::unique_ptr<ReadableFile>(new MemoryReadableFile(path, std::make_shared<std::string>(*it->second)));
  }
  Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path, const FileOptions&) override {
    std::lock_guard<std::mutex> lock(mu_);
    const std::string parent = ParentDir(path);
    if (parent != "." && !dirs_.count(parent)) return Status::NotFound(parent + ": no such directory");
    files_[path] = std::make_shared<std::string>();
    return std::unique_ptr<WritableFile>(new MemoryWritableFile(this, path));
  }
  bool FileExists(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    return files_.count(path) || dirs_.count(path);
  }
  bool IsDirectory(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    return dirs_.count(path) > 0;
  }
  Result<uint64_t> GetFileSize(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = files_.find(path);
    if (it == files_.end()) return Status::NotFound(path + ": no such file or directory");
    return static_cast<uint64_t>(it->second->size());
  }
  Status RenameFile(const std::string& from, const std::string& to) override {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = files_.find(from);
    if (it == files_.end()) return Status::NotFound(from + ": no such file or directory");
    files_[to] = it->second;
    files_.erase(from);
    return Status::Ok();
  }
  Status RemoveFile(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (files_.erase(path) == 0) return Status::NotFound(path + ": no such file or directory");
    return Status::Ok();
  }
  Status CreateDirs(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    for (std::string p = path; !p.empty() && p != "." && p != "/"; p = ParentDir(p)) {
      if (files_.count(p)) return Status::InvalidArgument(p + ": is a file, not a directory");
      dirs_.insert(p);
      if (ParentDir(p) == p) break;
    }
    return Status::Ok();
  }
  Result<bool> CreateNewDir(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    const std::string parent = ParentDir(path);
    if (parent != "." && parent != "/" && !dirs_.count(parent)) return Status::NotFound(parent + ": no such directory");
    if (files_.count(path) || dirs_.count(path)) return false;
    dirs_.insert(path);
    return true;
  }
  Status RemoveDir(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (dirs_.erase(path) == 0) return Status::NotFound(path + ": no such directory");
    return Status::Ok();
  }
  Result<std::vector<std::string>> ListDir(const std::string& path) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (!dirs_.count(path)) return Status::NotFound(path + ": no such directory");
    std::set<std::string> names;
    auto add = [&](const std::string& p) {
      if (ParentDir(p) == path) names.insert(p.substr(path.size() + 1));
    };
    for (const auto& [p, unused] : files_) add(p);
    for (const auto& p : dirs_) add(p);
    return std::vector<std::string>(names.begin(), names.end());
  }
  Status SyncDir(const std::string&) override { return Status::Ok(); }
  Result<std::unique_ptr<FileLock>> LockFile(const std::string& path) override { return Lock(path, true); }
  Result<std::unique_ptr<FileLock>> TryLockFile(const std::string& path) override { return Lock(path, false); }

  void Unlock(const std::string& path) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      locked_.erase(path);
    }
    unlocked_.notify_all();
  }

  Status AppendTo(const std::string& path, const void* data, size_t n) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = files_.find(path);
    if (it == files_.end()) return Status::IOError(path + ": file was removed while open");
    it->second->append(static_cast<const char*>(data), n);
    return Status::Ok();
  }
  Result<std::unique_ptr<FileLock>> Lock(const std::string& path, bool wait) {
    std::unique_lock<std::mutex> lock(mu_);
    const std::string parent = ParentDir(path);
    if (parent != "." && parent != "/" && !dirs_.count(parent)) return Status::NotFound(parent + ": no such directory");
    if (dirs_.count(path)) return Status::InvalidArgument(path + ": is not a regular file");
    if (!files_.count(path)) files_[path] = std::make_shared<std::string>();
    if (!wait && locked_.count(path)) return std::unique_ptr<FileLock>();
    unlocked_.wait(lock, [&] { return locked_.count(path) == 0; });
    locked_.insert(path);
    return std::unique_ptr<FileLock>(new MemoryFileLock(this, path));
  }
  uint64_t SizeOf(const std::string& path) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = files_.find(path);
    return it == files_.end() ? 0 : it->second->size();
  }

 private:
  std::mutex mu_;
  std::map<std::string, Contents> files_;
  std::set<std::string> dirs_;
  std::set<std::string> locked_;  // paths whose lock is held
  std::condition_variable unlocked_;
};

MemoryFileLock::~MemoryFileLock() { fs_->Unlock(path_); }

Status MemoryWritableFile::Append(const void* data, size_t n) {
  if (closed_) return Status::IOError(path_ + ": append after close");
  return fs_->AppendTo(path_, data, n);
}
uint64_t MemoryWritableFile::Size() const { return fs_->SizeOf(path_); }

}  // namespace

std::unique_ptr<FileSystem> NewMemoryFileSystem() { return std::make_unique<MemoryFileSystem>(); }

}  // namespace voxstore
