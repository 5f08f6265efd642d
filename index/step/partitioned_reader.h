// The read side of a partitioned store (index/step/partitioned_ingest.h; docs/store_format.md,
// "Partitioned stores"): its top catalog and partitions.json, and one partition's time step.
//
// A plain store opens as a store of one partition (the store itself), so a distributed query of one
// rank and every tool that walks partitions treat both kinds alike.
// Before a partition's step is used its entry's ingest token is compared with the top catalog's:
// an ingest killed after some partitions republished a step leaves tokens that disagree, and the
// reader fails with one line naming the partition, never mixing two ingests in one answer.
// Ownership: the FileSystem is not owned. Thread safety: the values are immutable after opening.
#pragma once

#include <optional>

#include <map>

#include <cstdint>
#include <string>

#include "index/partition/partition_layout.h"
#include "index/step/time_step_reader.h"
#include "storage/store/catalog.h"

namespace voxstore::index {

struct PartitionedStore {
  Catalog catalog;         // the top catalog (catalog.description().partitions = p)
  PartitionLayout layout;  // p partition directories (a plain store: the store itself)
  // When not empty, the p partition catalogs as read once (a Step's snapshot, index/store/): then
  // OpenPartitionCatalog and everything above it use these instead of re-reading the files (a
  // partition without one, whose catalog could not be read, is read again when opened).
  std::vector<std::optional<Catalog>> partition_catalogs;
  int partitions() const { return layout.partitions(); }
};

// Opens the top catalog and, when it has more than one partition, partitions.json.
Result<PartitionedStore> OpenPartitionedStore(FileSystem* fs, const std::string& dir);

// Opens partition r's catalog (or copies its snapshot, see above) and checks that it describes the store's dataset as a plain store:
// "store S: partition 1 (S/part-001): S/part-001: not a voxstore store (no catalog.json)".
Result<Catalog> OpenPartitionCatalog(FileSystem* fs, const PartitionedStore& store, int r);

// Checks that partition r (its catalog `partition`) holds `timestep` from the ingest the top
// catalog lists; NotFound when the top catalog does not list the step.
Status CheckPartitionStep(const PartitionedStore& store, int r, const Catalog& partition, int64_t timestep);

// The bytes on disk of every file of `timestep`, by file name, summed over the partitions (for a
// step's size table: bricks, index, metacells, and the block files of a step of an earlier version).
Result<std::map<std::string, uint64_t>> StepFileBytes(FileSystem* fs, const PartitionedStore& store, int64_t timestep);

// OpenPartitionCatalog + CheckPartitionStep + OpenTimeStep: rank r's view of `timestep`.
Result<TimeStep> OpenPartitionTimeStep(FileSystem* fs, const PartitionedStore& store, int r, int64_t timestep,
                                       const FileOptions& brick_file_options = {});

}  // namespace voxstore::index
