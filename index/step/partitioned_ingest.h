// IngestPartitionedTimeStep: adds one time step to a partitioned store (dissertation §4.4.1;
// docs/store_format.md, "Partitioned stores"), so that each of p ranks can answer its share of any
// isosurface query from its own disk.
//
// One pass over the source computes every metacell once (index/step/time_step_ingest.h, the same
// stages as a plain ingest). The stored metacells are striped over the p partitions
// (index/partition/span_space_striping.h); each partition gets its own compact interval tree, brick
// file (records in its tree's order), index blob and metacell map (the BONO tree over the whole grid,
// locating the partition's own records), so every partition directory is a plain store of its share. When the
// records exceed the memory budget, one second pass distributes them into bucket files by
// (partition, position) and the partitions' brick files are written one after another, as in the
// plain external path.
//
// Atomicity: the step is published in each partition by its own catalog (atomic), every partition
// entry and the top entry carry the same fresh ingest token, and the top catalog lists the step only
// after every partition has published it. A killed ingest thus leaves either the old step or,
// for partitions already republished, entries whose token the top catalog does not list, which
// readers reject with one line (index/step/partitioned_reader.h); ingesting the step again repairs it.
// Several writers: the top store's lock is held while partitions.json is created and from the first
// partition's publish to the top one's, so concurrent ingests (of one step or of several) each
// publish all their entries in one go and every partition ends with the token the top lists. A
// failed or cancelled ingest removes its step directories in every partition and the top store.
// Thread safety: any number of ingests, in any processes, may write one store at once. The
// FileSystem, source and progress are not owned.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "index/step/time_step_ingest.h"

namespace voxstore::index {

struct PartitionOptions {
  int partitions = 2;             // p >= 2 (a store of one partition is a plain store)
  std::vector<std::string> dirs;  // empty: S/part-000 … ; else p distinct directories, relative to S or absolute
};

struct PartitionedIngestResult {
  TimeStepEntry entry;                          // the top catalog's entry (figures summed over partitions)
  std::vector<TimeStepEntry> partition_entries;  // what each partition published, by rank
  uint64_t token = 0;                           // the ingest token every entry carries
  uint64_t input_bytes = 0;
  double seconds = 0;
  bool external = false;
  uint64_t buckets = 0;
};

// Memory the partitioned ingest needs beyond the records (IngestFixedMemoryBytes plus the striping's
// copies of the intervals).
uint64_t PartitionedIngestFixedMemoryBytes(const VolumeInfo& info, int metacell_size);

// Ingests `source` as `timestep` into the partitioned store `store_dir`, creating it (and its
// partitions.json and partition stores) when missing. An existing store must describe the same
// dataset with the same partition count, and partition_options.dirs, when given, must match the
// recorded ones; one-line errors otherwise.
Result<PartitionedIngestResult> IngestPartitionedTimeStep(FileSystem* fs, const std::string& store_dir,
                                                          int64_t timestep, VolumeSource* source,
                                                          const IngestOptions& options,
                                                          const PartitionOptions& partition_options,
                                                          Progress* progress);

}  // namespace voxstore::index
