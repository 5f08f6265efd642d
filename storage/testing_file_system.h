// Test wrappers over any FileSystem (STYLE.md, practice 4; leveldb's fault-injection env and
// ninja's logging disk interface).
//
// FaultInjectingFileSystem forwards every call to a base FileSystem and can inject the failures a
// storage engine must survive: the Nth append fails, renames fail, reads come back short, a bit
// flips in what a read returns, and a crash that loses every byte not yet made durable by
// WritableFile::Sync() (DropUnsyncedData()). RecordingFileSystem forwards everything and logs
// (path, offset, length) of every ReadableFile::ReadAt, so a test can prove reads are sequential.
//
// Both wrappers report MappedData() == nullptr, so a file opened with FileOptions::use_mmap is read
// through ReadAt and every read is seen (faulted or logged). Directory operations (create, rename,
// remove) are treated as durable as soon as they return; only file contents can be lost. File locks
// and CreateNewDir are forwarded to the base unchanged.
// Ownership: the base FileSystem is not owned and must outlive the wrapper and its files.
// Thread safety: both wrappers may be used from many threads, like any FileSystem; fault settings
// and the log are guarded by a mutex.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "voxstore/file_system.h"

namespace voxstore {

// Forwards every call to `base`; the wrappers below override only what they change (leveldb's
// EnvWrapper).
class ForwardingFileSystem : public FileSystem {
 public:
  explicit ForwardingFileSystem(FileSystem* base) : base_(base) {}

  Result<std::unique_ptr<ReadableFile>> NewReadableFile(const std::string& path,
                                                        const FileOptions& options = {}) override {
    return base_->NewReadableFile(path, options);
  }
  Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path,
                                                        const FileOptions& options = {}) override {
    return base_->NewWritableFile(path, options);
  }
  bool FileExists(const std::string& path) override { return base_->FileExists(path); }
  bool IsDirectory(const std::string& path) override { return base_->IsDirectory(path); }
  Result<uint64_t> GetFileSize(const std::string& path) override { return base_->GetFileSize(path); }
  Status RenameFile(const std::string& from, const std::string& to) override {
    return base_->RenameFile(from, to);
  }
  Status RemoveFile(const std::string& path) override { return base_->RemoveFile(path); }
  Status CreateDirs(const std::string& path) override { return base_->CreateDirs(path); }
  Result<bool> CreateNewDir(const std::string& path) override { return base_->CreateNewDir(path); }
  Status RemoveDir(const std::string& path) override { return base_->RemoveDir(path); }
  Result<std::vector<std::string>> ListDir(const std::string& path) override { return base_->ListDir(path); }
  Status SyncDir(const std::string& path) override { return base_->SyncDir(path); }
  Result<std::unique_ptr<FileLock>> LockFile(const std::string& path) override { return base_->LockFile(path); }
  Result<std::unique_ptr<FileLock>> TryLockFile(const std::string& path) override {
    return base_->TryLockFile(path);
  }

 protected:
  FileSystem* base() const { return base_; }

 private:
  FileSystem* base_;
};

class FaultInjectingFileSystem final : public ForwardingFileSystem {
 public:
  explicit FaultInjectingFileSystem(FileSystem* base) : ForwardingFileSystem(base) {}

  // Makes the nth (1-based) WritableFile::Append from now on, counting only files whose path
  // contains `path_substring` (empty: every file), fail with an IOError and write nothing.
  // Later appends succeed again. n == 0 disables the fault.
  void FailNthWrite(uint64_t n, const std::string& path_substring = "");
  // While on, RenameFile fails with an IOError and changes nothing.
  void FailRenames(bool on);
  // Every ReadAt of a file whose path contains `path_substring` returns at most `max_bytes`
  // bytes, as if the file ended early. Replaces any earlier short-read setting.
  void ShortReads(const std::string& path_substring, size_t max_bytes);
  // Every ReadAt of the file `path` whose range covers byte `offset` returns half the bytes asked
  // for (tied to a place in the file, not to a count of calls, so reads in flight may come in any
  // order). Replaces any earlier setting of this kind.
  void ShortReadsCovering(const std::string& path, uint64_t offset);
  // Every ReadAt of the file `path` whose range covers byte `offset` returns that byte with bit
  // `bit` (0..7) inverted. The file itself is unchanged. Several flips may be set.
  void FlipBit(const std::string& path, uint64_t offset, int bit = 0);
  // Removes every fault set above.
  void ClearFaults();

  // Appends seen so far (successful or failed), across all files.
  uint64_t appends() const;

  // Simulates a crash: every file written through this wrapper is cut back to the size it had at
  // its last successful Sync() (0 when never synced); files created or renamed into place keep
  // their directory entries. REQUIRES: no file of this wrapper is open for writing.
  Status DropUnsyncedData();

  Result<std::unique_ptr<ReadableFile>> NewReadableFile(const std::string& path,
                                                        const FileOptions& options = {}) override;
  Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path,
                                                        const FileOptions& options = {}) override;
  Status RenameFile(const std::string& from, const std::string& to) override;
  Status RemoveFile(const std::string& path) override;

 private:
  class Readable;
  class Writable;
  // Hooks used by this wrapper's files.
  Status BeforeAppend(const std::string& path);
  void OnSync(const std::string& path, uint64_t synced_size);
  void ApplyReadFaults(const std::string& path, uint64_t offset, char* buf, size_t* n) const;

  struct BitFlip {
    std::string path;
    uint64_t offset;
    int bit;
  };

  mutable std::mutex mu_;
  uint64_t appends_ = 0;
  uint64_t fail_countdown_ = 0;  // 0: off; else the matching append that fails, counted down
  std::string fail_substring_;
  bool fail_renames_ = false;
  bool short_reads_ = false;
  std::string short_substring_;
  size_t short_max_bytes_ = 0;
  std::string short_covering_path_;
  std::optional<uint64_t> short_covering_offset_;
  std::vector<BitFlip> flips_;
  std::map<std::string, uint64_t> synced_size_;  // files written through this wrapper
};

// One logged ReadableFile::ReadAt call.
struct ReadRecord {
  std::string path;
  uint64_t offset = 0;
  uint64_t length = 0;  // bytes requested
  bool operator==(const ReadRecord&) const = default;
};

class RecordingFileSystem final : public ForwardingFileSystem {
 public:
  explicit RecordingFileSystem(FileSystem* base) : ForwardingFileSystem(base) {}

  // Every ReadAt since construction or the last Clear(), in call order.
  std::vector<ReadRecord> reads() const;
  // The calls of reads() whose path is `path`.
  std::vector<ReadRecord> ReadsOf(const std::string& path) const;
  void Clear();

  Result<std::unique_ptr<ReadableFile>> NewReadableFile(const std::string& path,
                                                        const FileOptions& options = {}) override;

 private:
  class Readable;
  void Log(ReadRecord record);

  mutable std::mutex mu_;
  std::vector<ReadRecord> reads_;
};

}  // namespace voxstore
