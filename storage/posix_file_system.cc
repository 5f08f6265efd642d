// The POSIX FileSystem: the only file that includes <fcntl.h>, <sys/file.h> (flock) and <sys/mman.h>.
#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "storage/base/aligned_buffer.h"
#include "voxstore/file_system.h"

namespace voxstore {
namespace {

Status PosixError(const std::string& path, const char* what) {
  const int err = errno;
  std::string msg = path + ": " + what + " failed: " + std::strerror(err);
  if (err == ENOENT) return Status::NotFound(path + ": no such file or directory");
  return Status::IOError(msg);
}

class PosixReadableFile final : public ReadableFile {
 public:
  PosixReadableFile(std::string path, int fd, uint64_t size, bool direct, const char* map)
      : path_(std::move(path)), fd_(fd), size_(size), direct_(direct), map_(map) {}
  ~PosixReadableFile() override {
    if (map_ != nullptr) munmap(const_cast<char*>(map_), size_);
    close(fd_);
  }

  Result<size_t> ReadAt(uint64_t offset, void* buf, size_t n) const override {
    if (offset >= size_) return size_t{0};
    if (map_ != nullptr) {
      const size_t count = std::min<uint64_t>(n, size_ - offset);
      std::memcpy(buf, map_ + offset, count);
      return count;
    }
    size_t done = 0;
    while (done < n) {
      const ssize_t r = pread(fd_, static_cast<char*>(buf) + done, n - done, static_cast<off_t>(offset + done));
      if (r < 0) {
        if (errno == EINTR) continue;
        return PosixError(path_, "read");
      }
      if (r == 0) break;
      done += static_cast<size_t>(r);
      if (direct_ && done % kDirectIoAlignment != 0) break;  // a short direct read ends at EOF
    }
    return done;
  }
  uint64_t Size() const override { return size_; }
  size_t alignment() const override { return direct_ ? kDirectIoAlignment : 1; }
  const char* MappedData() const override { return map_; }
  void DropCache() const override { posix_fadvise(fd_, 0, 0, POSIX_FADV_DONTNEED); }
  const std::string& path() const override { return path_; }

 private:
  std::string path_;
  int fd_;
  uint64_t size_;
  bool direct_;
  const char* map_;
};

// Buffers appends; with direct I/O, writes whole aligned blocks and the unaligned tail buffered.
class PosixWritableFile final : public WritableFile {
 public:
  PosixWritableFile(std::string path, int fd, bool direct, size_t buffer_bytes)
      : path_(std::move(path)), fd_(fd), direct_(direct),
        buffer_(buffer_bytes ? AlignUp(buffer_bytes, kDirectIoAlignment) : kDefaultBufferBytes) {}
  ~PosixWritableFile() override {
    if (fd_ >= 0) (void)Close();
  }

  Status Append(const void* data, size_t n) override {
    if (fd_ < 0) return Status::IOError(path_ + ": append after close");
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
      const size_t take = std::min(n, buffer_.size() - used_);
      std::memcpy(buffer_.data() + used_, p, take);
      used_ += take;
      p += take;
      n -= take;
      size_ += take;
      if (used_ == buffer_.size()) VOXSTORE_RETURN_IF_ERROR(FlushBuffer(/*final=*/false));
    }
    return Status::Ok();
  }
  Status Sync() override {
    VOXSTORE_RETURN_IF_ERROR(FlushBuffer(/*final=*/true));
    if (fdatasync(fd_) != 0) return PosixError(path_, "fsync");
    return Status::Ok();
  }
  Status Close() override {
    if (fd_ < 0) return Status::Ok();
    Status s = FlushBuffer(/*final=*/true);
    if (close(fd_) != 0 && s.ok()) s = PosixError(path_, "close");
    fd_ = -1;
    return s;
  }
  uint64_t Size() const override { return size_; }

 private:
  static constexpr size_t kDefaultBufferBytes = 4 << 20;

  Status WriteAll(const char* p, size_t n) {
    while (n > 0) {
      const ssize_t w = write(fd_, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        return PosixError(path_, "write");
      }
      p += w;
      n -= static_cast<size_t>(w);
    }
    return Status::Ok();
  }

  // Writes the buffer. Direct files keep an unaligned tail unless `final`, when O_DIRECT is
  // switched off for the tail (the file's last partial block cannot be written directly).
  Status FlushBuffer(bool final) {
    size_t n = used_;
    if (direct_) {
      n = AlignDown(used_, kDirectIoAlignment);
      if (final && n < used_) {
        VOXSTORE_RETURN_IF_ERROR(WriteAll(buffer_.data(), n));
        fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) & ~O_DIRECT);
        direct_ = false;
        VOXSTORE_RETURN_IF_ERROR(WriteAll(buffer_.data() + n, used_ - n));
        used_ = 0;
        return Status::Ok();
      }
    }
    VOXSTORE_RETURN_IF_ERROR(WriteAll(buffer_.data(), n));
    std::memmove(buffer_.data(), buffer_.data() + n, used_ - n);
    used_ -= n;
    return Status::Ok();
  }

  std::string path_;
  int fd_;
  bool direct_;
  AlignedBuffer buffer_;
  size_t used_ = 0;
  uint64_t size_ = 0;
};

// flock(2) on a descriptor of its own; closing the descriptor (or the process dying) releases it.
class PosixFileLock final : public FileLock {
 public:
  PosixFileLock(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  ~PosixFileLock() override { close(fd_); }
  const std::string& path() const override { return path_; }

 private:
  std::string path_;
  int fd_;
};

// Opens (creating) `path` and flocks it; nullptr when `wait` is false and another holder has it.
Result<std::unique_ptr<FileLock>> LockPosixFile(const std::string& path, bool wait) {
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return PosixError(path, "open lock file");
  while (flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0) {
    if (errno == EINTR) continue;
    const bool busy = errno == EWOULDBLOCK;
    Status s = busy ? Status::Ok() : PosixError(path, "flock");
    close(fd);
    if (busy) return std::unique_ptr<FileLock>();
    return s;
  }
  return std::unique_ptr<FileLock>(new PosixFileLock(path, fd));
}

class PosixFileSystem final : public FileSystem {
 public:
  Result<std::unique_ptr<ReadableFile>> NewReadableFile(const std::string& path,
                                                        const FileOptions& options) override {
    int fd = -1;
    bool direct = false;
    if (options.direct_io && !options.use_mmap) {
      fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_DIRECT);
      direct = fd >= 0;
    }
    if (fd < 0) fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return PosixError(path, "open");
    struct stat st;
    if (fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
      close(fd);
      return Status::InvalidArgument(path + ": is not a regular file");
    }
    const uint64_t size = static_cast<uint64_t>(st.st_size);
    const char* map = nullptr;
    if (options.use_mmap && size > 0) {
      void* m = mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
      if (m == MAP_FAILED) {
        close(fd);
        return PosixError(path, "mmap");
      }
      map = static_cast<const char*>(m);
    }
    return std::unique_ptr<ReadableFile>(new PosixReadableFile(path, fd, size, direct, map));
  }

  Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path,
                                                        const FileOptions& options) override {
    const int flags = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
    int fd = -1;
    bool direct = false;
    if (options.direct_io) {
      fd = open(path.c_str(), flags | O_DIRECT, 0644);
      direct = fd >= 0;
    }
    if (fd < 0) fd = open(path.c_str(), flags, 0644);
    if (fd < 0) return PosixError(path, "create");
    return std::unique_ptr<WritableFile>(new PosixWritableFile(path, fd, direct, options.write_buffer_bytes));
  }

  bool FileExists(const std::string& path) override { return access(path.c_str(), F_OK) == 0; }
  bool IsDirectory(const std::string& path) override {
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
  }
  Result<uint64_t> GetFileSize(const std::string& path) override {
    struct stat st;
    if (stat(path.c_str(), &st) != 0) return PosixError(path, "stat");
    return static_cast<uint64_t>(st.st_size);
  }
  Status RenameFile(const std::string& from, const std::string& to) override {
    if (rename(from.c_str(), to.c_str()) != 0) return PosixError(from, "rename");
    return Status::Ok();
  }
  Status RemoveFile(const std::string& path) override {
    if (unlink(path.c_str()) != 0) return PosixError(path, "unlink");
    return Status::Ok();
  }
  Status CreateDirs(const std::string& path) override {
    if (path.empty() || IsDirectory(path)) return Status::Ok();
    const std::string parent = ParentDir(path);
    if (parent != path && parent != ".") VOXSTORE_RETURN_IF_ERROR(CreateDirs(parent));
    if (mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) return PosixError(path, "mkdir");
    return Status::Ok();
  }
  Result<bool> CreateNewDir(const std::string& path) override {
    if (mkdir(path.c_str(), 0755) == 0) return true;
    if (errno == EEXIST) return false;
    return PosixError(path, "mkdir");
  }
  Status RemoveDir(const std::string& path) override {
    if (rmdir(path.c_str()) != 0) return PosixError(path, "rmdir");
    return Status::Ok();
  }
  Result<std::vector<std::string>> ListDir(const std::string& path) override {
    DIR* dir = opendir(path.c_str());
    if (dir == nullptr) return PosixError(path, "opendir");
    std::vector<std::string> names;
    while (dirent* e = readdir(dir)) {
      const std::string name = e->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    closedir(dir);
    std::sort(names.begin(), names.end());
    return names;
  }
  Status SyncDir(const std::string& path) override {
    const int fd = open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return PosixError(path, "open directory");
    const int rc = fsync(fd);
    close(fd);
    if (rc != 0) return PosixError(path, "fsync directory");
    return Status::Ok();
  }
  Result<std::unique_ptr<FileLock>> LockFile(const std::string& path) override {
    return LockPosixFile(path, /*wait=*/true);
  }
  Result<std::unique_ptr<FileLock>> TryLockFile(const std::string& path) override {
    return LockPosixFile(path, /*wait=*/false);
  }
};

}  // namespace

FileSystem* DefaultFileSystem() {
  static PosixFileSystem fs;
  return &fs;
}

}  // namespace voxstore
