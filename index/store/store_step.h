// StoreStep: the Store's implementation of the opaque voxstore::Step (voxstore/store.h), and what
// the query and render layers reach through it: one partition's view of the step for a rank's
// query, and every partition's metacells as one volume for the renderers and box read-backs.
//
// A StoreStep keeps the catalogs as they were when it was opened (a snapshot): what it opens later
// is that generation of the step, checked against the ingest token the snapshot lists, so a step
// replaced meanwhile gives one line ("an interrupted ingest? ...", or a missing file), never a mix.
// Files are opened on first use and kept; a rank of a partitioned store opens only its partition.
// Thread safety: immutable to its users; the lazily opened parts are guarded by a mutex.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "index/step/partitioned_reader.h"
#include "index/step/step_metacells.h"
#include "index/step/time_step_reader.h"
#include "voxstore/store.h"

namespace voxstore::index {

class StoreStep final : public Step {
 public:
  // REQUIRES: `store` lists `timestep`.
  StoreStep(FileSystem* fs, PartitionedStore store, int64_t timestep, const OpenStepOptions& options);

  int64_t timestep() const override { return entry_.timestep; }
  const VolumeInfo& info() const override { return store_.catalog.description().volume; }
  const StoreDescription& description() const override { return store_.catalog.description(); }
  const TimeStepEntry& entry() const override { return entry_; }
  Result<std::unique_ptr<VolumeSource>> ReadBox(const VoxelBox& box) const override;
  Result<StepHistogram> Histogram() const override;

  FileSystem* fs() const { return fs_; }
  const PartitionedStore& store() const { return store_; }
  int partitions() const { return store_.partitions(); }
  // Partition r's tree and bricks (a plain store: r = 0), opened on first use.
  Result<const TimeStep*> Partition(int r) const;
  // Every partition's metacells, opened on first use.
  Result<std::shared_ptr<const StepMetacells>> Metacells() const;

 private:
  FileSystem* fs_;
  PartitionedStore store_;
  TimeStepEntry entry_;
  OpenStepOptions options_;
  mutable std::mutex mu_;  // guards the two below
  mutable std::vector<std::unique_ptr<TimeStep>> partitions_;
  mutable std::shared_ptr<const StepMetacells> metacells_;
};

// The StoreStep behind a Step of the public API (every Step is one).
const StoreStep& AsStoreStep(const Step& step);

}  // namespace voxstore::index
