// Catalog: the time-varying store (dissertation §4.5; DESIGN.md, "Store"). A store is a directory
// holding `catalog.json` — the dataset description and one entry per published time step — and,
// per time step, a directory `t<6-digit step>-<6-digit generation>` with that step's files (brick
// files, index blobs). docs/store_format.md specifies the JSON and the protocol below.
//
// Writing a step: BeginStep(t) creates a fresh directory (a new generation, created exclusively, so
// two writers never share one), owned by this writer for the StepWriter's lifetime (a lock on its
// `writer.lock`; storage/store/writer_directory.h). The caller writes and syncs its files there,
// then PublishStep() makes it visible atomically: fsync the step directory and the store
// directory, write catalog.json.tmp, fsync, rename it over catalog.json, fsync the store directory,
// and only then remove the directory of the generation it replaced (unless a reader pins it:
// storage/store/reader_pin.h; a later writer removes it once unpinned). Published files are never
// modified, so a failed or killed ingest leaves every published step intact and readable. A
// StepWriter destroyed unpublished (a failed or cancelled ingest) removes its directory.
//
// Several processes may write one store at once. The store's writer lock (`catalog.lock`, a flock;
// LockStore()) is held only for short critical sections: creating the store, BeginStep's choice of
// a directory, and PublishStep, which re-reads catalog.json under the lock and applies its one
// entry to the steps it finds there, so parallel ingests of different steps all land and two
// ingests of one step leave one of them (the last to publish). Unpublished step directories whose
// writer is gone (its lock can be taken: the kernel drops a killed process's flocks) are removed
// under the lock by the next BeginStep or PublishStep; those of live writers are left alone.
// Removal is best effort: a directory that cannot be removed is retried by a later writer.
// Ownership: the FileSystem is not owned and must outlive the Catalog and its StepWriters.
// Thread safety: all methods may be called from many threads; BeginStep and PublishStep are
// serialized by an internal mutex and, across Catalog objects and processes, by the store lock.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/file_system.h"
#include "voxstore/store.h"
#include "storage/store/brick_format.h"
#include "storage/store/writer_directory.h"

namespace voxstore {

inline constexpr uint32_t kStoreFormatVersion = 1;
inline constexpr char kCatalogFileName[] = "catalog.json";
inline constexpr char kStoreLockFileName[] = "catalog.lock";  // the store's writer lock
inline constexpr int64_t kMaxTimestep = 999999;  // six digits in a step directory name

// A fresh directory for the files of one time step, owned by this writer (see BeginStep). Move-only.
// Destroyed before PublishStep succeeded, it removes the directory and everything in it.
class StepWriter {
 public:
  int64_t timestep = 0;
  std::string directory;  // name inside the store; goes into TimeStepEntry::directory
  std::string path;       // the directory's path, for creating files

  bool published() const { return !owner_.has_value(); }

 private:
  friend class Catalog;
  std::optional<WriterDirectory> owner_;  // empty once published
};

// The store's writer lock, held while this object lives (Catalog::LockStore). Move-only.
class StoreLock {
 public:
  const std::string& dir() const { return dir_; }

 private:
  friend class Catalog;
  std::string dir_;
  std::unique_ptr<FileLock> lock_;
};

// "t000003-000002".
std::string StepDirectoryName(int64_t timestep, uint64_t generation);
// Parses names of that form (exactly 6 digits, '-', at least 6 digits); false for anything else.
bool ParseStepDirectoryName(std::string_view name, int64_t* timestep, uint64_t* generation);

class Catalog {
 public:
  // Creates a store in `dir` (creating the directory) or, when `dir` already holds one, opens it
  // and checks that it describes the same dataset: "store S: grid 64x64x64 uint8 differs from the
  // input's 32x32x32 uint16" (likewise metacell size, partitions, compression, spacing).
  static Result<Catalog> Create(FileSystem* fs, const std::string& dir, const StoreDescription& description);
  // Opens an existing store, reading only catalog.json: "S: not a voxstore store (no
  // catalog.json)"; malformed JSON or a bad field gives one line naming the file and the field.
  static Result<Catalog> Open(FileSystem* fs, const std::string& dir);

  const std::string& dir() const { return dir_; }
  const StoreDescription& description() const { return description_; }
  // This catalog as last read or published (a snapshot; nothing is re-read).
  Catalog Copy() const;
  // Published time steps, increasing.
  std::vector<int64_t> timesteps() const;
  std::vector<TimeStepEntry> entries() const;
  std::optional<TimeStepEntry> Find(int64_t timestep) const;
  // Path of a published step's directory.
  std::string StepPath(const TimeStepEntry& entry) const { return JoinPath(dir_, entry.directory); }

  // Takes the store's writer lock (catalog.lock), waiting while another writer holds it. Hold it
  // only for short critical sections; PublishStep takes it itself unless handed it.
  Result<StoreLock> LockStore() const;

  // Creates a new generation's directory for `timestep` (0 .. kMaxTimestep), owned by the returned
  // writer, and removes step directories abandoned by dead writers.
  Result<StepWriter> BeginStep(int64_t timestep);
  // Publishes (or replaces) entry.timestep with the files in entry.directory, which hold only
  // synced files and must be `step`'s directory (then `step` becomes published and its directory
  // stays) or, with `step` null, the step's published directory (new figures for it). Under the
  // store lock (taken here, or `held`, which must be this store's) it re-reads catalog.json and
  // applies this one entry to the steps found there, so other writers' steps are kept.
  // On failure the in-memory catalog is unchanged, no published directory is removed, and
  // catalog.json lists either the old or the new set of steps (both complete and readable).
  Status PublishStep(const TimeStepEntry& entry, StepWriter* step = nullptr, const StoreLock* held = nullptr);

 private:
  Catalog(FileSystem* fs, std::string dir, StoreDescription description, std::vector<TimeStepEntry> steps);
  // The published steps as catalog.json now lists them (re-read under the store lock).
  Result<std::vector<TimeStepEntry>> ReadSteps() const;
  // Removes every step directory not in `published`, other than `keep`, whose writer and readers
  // are gone.
  // REQUIRES: the store lock is held.
  void RemoveAbandonedDirectories(const std::vector<TimeStepEntry>& published, const std::string& keep);
  // Best-effort removal of `name` and what it holds; kept while a reader pins it.
  void RemoveDirectory(const std::string& name);

  FileSystem* fs_;
  std::string dir_;
  StoreDescription description_;
  std::unique_ptr<std::mutex> mu_;  // guards everything below
  std::vector<TimeStepEntry> steps_;  // by increasing timestep, as last read or published
};

}  // namespace voxstore
