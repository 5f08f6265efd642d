// OpenTimeStep: the read side of one published time step — its compact interval tree (loaded
// only when the step is asked for, §4.5) and a reader over its brick file.
// Thread safety: the returned TimeStep is immutable; its tree and reader may be used from many
// threads (storage/store/brick_file_reader.h).
#pragma once

#include <memory>

#include "index/compact_interval_tree.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "storage/metacell/metacell_grid.h"
#include "storage/store/brick_file_reader.h"
#include "storage/store/catalog.h"

namespace voxstore::index {

struct TimeStep {
  TimeStepEntry entry;
  MetacellGrid grid{{}, 8};
  ScalarType type = ScalarType::kUint8;
  CompactIntervalTree tree;
  std::unique_ptr<BrickFileReader> bricks;
};

// Opens `timestep` of `catalog`; "store S: no time step 7 (has 0..3)" when it is not published,
// and one-line errors naming the file for a damaged index or brick file. A partitioned store's top
// catalog holds no data (index/step/partitioned_reader.h opens its partitions): one-line error.
Result<TimeStep> OpenTimeStep(FileSystem* fs, const Catalog& catalog, int64_t timestep,
                              const FileOptions& brick_file_options = {});


}  // namespace voxstore::index
