// ReaderPin: a reader's claim on one published step directory of a store, so that a writer that
// replaces the step leaves the old generation's files in place until the reader is done with them
// (a Step opens some of its files lazily, long after it read the catalog). docs/store_format.md,
// "Readers", specifies the protocol.
//
// A pin is a file `readers/<step directory>.<pid>-<n>` in the store (or partition) directory,
// locked (FileSystem::LockFile, flock on POSIX) for the pin's lifetime; the kernel releases the
// lock when the reader's process dies, so a pin whose lock can be taken is stale. A writer removes
// a replaced or abandoned step directory only when no live pin names it (Catalog, under the store's
// writer lock); a directory it leaves is removed by a later writer once its readers are gone.
//
// A pin protects a generation only if it was still the published one after the pin was taken: the
// reader takes the pin, then re-reads the catalog (index/store/store_step.cc does this), because a
// writer that published before the pin existed may already be removing the directory.
// Thread safety: one thread at a time per object. The FileSystem is not owned and must outlive it.
#pragma once

#include <memory>
#include <string>

#include "voxstore/file_system.h"
#include "voxstore/status.h"

namespace voxstore {

inline constexpr char kReaderPinDirName[] = "readers";

class ReaderPin {
 public:
  // Pins the step directory `step_directory` (a name, e.g. "t000003-000002") of the store in
  // `store_dir`. Fails when the pin cannot be written (a read-only store: no writer can replace
  // anything there either).
  static Result<std::unique_ptr<ReaderPin>> Acquire(FileSystem* fs, const std::string& store_dir,
                                                    const std::string& step_directory);

  ReaderPin(const ReaderPin&) = delete;
  ReaderPin& operator=(const ReaderPin&) = delete;
  // Removes the pin file and releases its lock (best effort).
  ~ReaderPin();

 private:
  ReaderPin(FileSystem* fs, std::string path, std::unique_ptr<FileLock> lock);

  FileSystem* fs_;
  std::string path_;
  std::unique_ptr<FileLock> lock_;
};

// True when a live reader pins the step directory `step_directory` of the store in `store_dir`.
// Removes the stale pins it finds, of that directory or of directories that no longer exist.
// REQUIRES: the store's writer lock is held (Catalog::LockStore).
bool HasLiveReaders(FileSystem* fs, const std::string& store_dir, const std::string& step_directory);

}  // namespace voxstore
