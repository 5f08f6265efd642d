// WriterDirectory: a directory that one live writer owns while it fills it — an in-progress step
// directory of a store (storage/store/catalog.h) or a scratch directory inside a step
// (index/step/step_blocks.h). docs/store_format.md, "Writers", specifies the protocol.
//
// Ownership is a lock file, `writer.lock`, inside the directory, locked (FileSystem::LockFile,
// flock on POSIX) for the object's lifetime. The kernel releases the lock when the writer's process
// dies, so "the lock can be taken" means "the owner is gone": IsAbandoned() tells a cleaner which
// directories it may remove. Creation is exclusive (FileSystem::CreateNewDir), so two writers never
// share a directory. Between creating the directory and locking its file a directory has no lock,
// so creating a writer directory and deciding that one is abandoned must both happen under the
// store's writer lock (Catalog::LockStore), which is what the catalog and the block adder do.
//
// The destructor removes the directory and everything in it unless Keep() was called: a failed or
// cancelled writer (an ENOSPC, a bad input) cleans up after itself before its error is returned,
// and the space it took is freed. Removal is best effort; what stays behind has no live owner and
// is removed by the next writer of the store.
// Thread safety: one thread at a time per object. The FileSystem is not owned and must outlive it.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore {

inline constexpr char kWriterLockFileName[] = "writer.lock";

class WriterDirectory {
 public:
  // Creates the directory `path` and locks its writer.lock. std::nullopt when `path` already exists
  // (another writer's, or a leftover): the caller picks another name or removes the leftover.
  static Result<std::optional<WriterDirectory>> CreateNew(FileSystem* fs, const std::string& path);
  // True when the directory `path` has no live owner: its writer.lock is missing or can be taken.
  // REQUIRES: the store's writer lock is held (see above).
  static Result<bool> IsAbandoned(FileSystem* fs, const std::string& path);

  WriterDirectory(WriterDirectory&& other) noexcept;
  WriterDirectory& operator=(WriterDirectory&& other) noexcept;
  WriterDirectory(const WriterDirectory&) = delete;
  WriterDirectory& operator=(const WriterDirectory&) = delete;
  // Removes the directory and what it holds, unless kept (best effort).
  ~WriterDirectory();

  const std::string& path() const { return path_; }
  // The directory stays: removes writer.lock and releases the lock. Call it once the directory's
  // contents are published (under the store lock, so no cleaner sees the directory unlocked).
  void Keep();

 private:
  WriterDirectory(FileSystem* fs, std::string path, std::unique_ptr<FileLock> lock);
  void Abandon();

  FileSystem* fs_ = nullptr;
  std::string path_;
  std::unique_ptr<FileLock> lock_;  // null once kept or moved from
};

// Removes `path` and everything below it; stops at the first failure.
Status RemoveTree(FileSystem* fs, const std::string& path);

}  // namespace voxstore
