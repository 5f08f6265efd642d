// FileSystem: the only way voxstore touches files (STYLE.md, practice 4; leveldb's Env).
//
// Implementations: the POSIX one (DefaultFileSystem(); buffered, O_DIRECT or mmap per file), an
// in-memory one for tests (NewMemoryFileSystem()), and the fault-injecting and recording wrappers
// in storage/testing_file_system.h. Paths are plain strings with '/' separators.
//
// Direct I/O: a file opened with FileOptions::direct_io reports alignment() > 1; ReadAt then needs
// offset, length and buffer address to be multiples of it (use AlignedBuffer). Where the file system
// refuses O_DIRECT the file silently falls back to buffered I/O and alignment() is 1.
// Locks: LockFile / TryLockFile take an exclusive advisory lock on a file (POSIX: flock(2) on a
// descriptor of its own, so two locks of one file conflict within one process too, and the kernel
// releases a lock when its process dies; the in-memory file system has an in-process equivalent).
// They are what lets several processes write one store (storage/store/catalog.h).
// Thread safety: a FileSystem may be used from many threads; ReadableFile::ReadAt is safe to call
// concurrently; a WritableFile is used by one thread at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "voxstore/status.h"

namespace voxstore {

struct FileOptions {
  bool direct_io = false;  // bypass the page cache (O_DIRECT) where the file system allows it
  bool use_mmap = false;   // readable files only: serve reads from a read-only mapping
  size_t write_buffer_bytes = 0;  // writable files: bytes buffered before a write (0 = 4 MiB)
};

class ReadableFile {
 public:
  virtual ~ReadableFile() = default;
  // Reads up to n bytes at offset into buf; returns the count read (short only at end of file).
  virtual Result<size_t> ReadAt(uint64_t offset, void* buf, size_t n) const = 0;
  virtual uint64_t Size() const = 0;
  // Required alignment of offset, length and buffer for ReadAt (1 when not direct).
  virtual size_t alignment() const { return 1; }
  // The whole file's bytes when memory-mapped, else nullptr.
  virtual const char* MappedData() const { return nullptr; }
  // Asks the OS to drop this file's cached pages (for cold-cache measurements); best effort.
  virtual void DropCache() const {}
  virtual const std::string& path() const = 0;
};

class WritableFile {
 public:
  virtual ~WritableFile() = default;
  virtual Status Append(const void* data, size_t n) = 0;
  // Makes everything appended so far durable (fsync).
  virtual Status Sync() = 0;
  // Flushes and closes; further calls fail. Does not sync.
  virtual Status Close() = 0;
  virtual uint64_t Size() const = 0;
};

// An exclusive lock on a file (FileSystem::LockFile), held until this object is destroyed. The
// FileSystem that made it must outlive it.
class FileLock {
 public:
  virtual ~FileLock() = default;
  virtual const std::string& path() const = 0;
};

class FileSystem {
 public:
  virtual ~FileSystem() = default;
  virtual Result<std::unique_ptr<ReadableFile>> NewReadableFile(const std::string& path,
                                                                const FileOptions& options = {}) = 0;
  // Creates or truncates `path`.
  virtual Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path,
                                                                const FileOptions& options = {}) = 0;
  virtual bool FileExists(const std::string& path) = 0;
  virtual bool IsDirectory(const std::string& path) = 0;
  virtual Result<uint64_t> GetFileSize(const std::string& path) = 0;
  // Atomically replaces `to` with `from` (POSIX rename).
  virtual Status RenameFile(const std::string& from, const std::string& to) = 0;
  virtual Status RemoveFile(const std::string& path) = 0;
  // Creates `path` and missing parents; OK if it exists.
  virtual Status CreateDirs(const std::string& path) = 0;
  // Creates the one directory `path` (its parent must exist): true when this call created it,
  // false when `path` already existed (mkdir's EEXIST). Two callers never both get true.
  virtual Result<bool> CreateNewDir(const std::string& path) = 0;
  virtual Status RemoveDir(const std::string& path) = 0;
  // Names (not paths) of the entries of a directory, sorted.
  virtual Result<std::vector<std::string>> ListDir(const std::string& path) = 0;
  // Makes renames and creations inside `path` durable (fsync of the directory).
  virtual Status SyncDir(const std::string& path) = 0;
  // Takes the exclusive lock of the file `path`, creating it (empty) when missing, and waits until
  // no other holder has it. Removing the file while it is locked does not release the lock.
  virtual Result<std::unique_ptr<FileLock>> LockFile(const std::string& path) = 0;
  // Like LockFile, but never waits: nullptr when another holder (in any process) has the lock.
  virtual Result<std::unique_ptr<FileLock>> TryLockFile(const std::string& path) = 0;
};

// The process-wide POSIX file system. Never null; not owned by the caller.
FileSystem* DefaultFileSystem();
// A fresh in-memory file system (for tests); "synced" and "unsynced" data are the same.
std::unique_ptr<FileSystem> NewMemoryFileSystem();

// Reads the whole file at `path` into a string.
Result<std::string> ReadFileToString(FileSystem* fs, const std::string& path);
// Writes `data` to `path` atomically: path.tmp, fsync, rename, fsync of the parent directory. On
// failure path.tmp is removed (best effort). Two writers of one path must not run at once (they
// share path.tmp): the store's files are written under its writer lock (storage/store/catalog.h).
Status WriteFileAtomically(FileSystem* fs, const std::string& path, const std::string& data);
// "a/b" from "a/b/c"; "." when there is no '/'.
std::string ParentDir(const std::string& path);
// "a/b" + "c" → "a/b/c".
std::string JoinPath(const std::string& dir, const std::string& name);

}  // namespace voxstore
