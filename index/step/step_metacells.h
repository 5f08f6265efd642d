// StepMetacells: a published time step as a volume — every metacell of its grid, found through the
// metacell maps (index/spatial/metacell_map.h) in the bricks of the store's partitions — for the
// renderers and the box read-back. The store module owns where these files are; callers only name
// the store and the step.
//
// A step written by an earlier voxstore has no metacell map; it rendered from block files of its
// own (storage/blocks/), which it still does: `block_dir` names the directory holding them.
// Ownership: owns its readers. Thread safety: immutable after opening; the readers and maps may be
// used from many threads.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "index/spatial/metacell_map.h"
#include "index/step/partitioned_reader.h"
#include "index/step/record_chunk_cache.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/file_system.h"
#include "storage/metacell/metacell_grid.h"
#include "storage/store/brick_file_reader.h"

namespace voxstore::index {

// One partition's bricks and the map locating its records.
struct StepMetacellPart {
  std::unique_ptr<BrickFileReader> bricks;
  std::unique_ptr<MetacellMap> map;
};

// Decoded chunks a step keeps for its record look-ups (RecordChunkCache).
inline constexpr size_t kStepChunkCacheBytes = size_t{32} << 20;

struct StepMetacells {
  std::string store;
  int64_t timestep = 0;
  VolumeInfo info;
  MetacellGrid grid{{}, 8};
  std::vector<StepMetacellPart> parts;  // one per partition; empty for a step of an earlier version
  std::string block_dir;                // such a step's directory with its block files; else empty
  std::unique_ptr<RecordChunkCache> chunks;  // the chunks ReadMetacells() read last
  // Every metacell's gradient-magnitude range by id (index/step/gradient_ranges.h); empty for a step
  // written before they were recorded.
  std::vector<ValueRange> gradient_ranges;

  // Metacell id's (vmin, vmax); a constant metacell's value is its vmin. REQUIRES: !parts.empty().
  ValueRange range(uint32_t id) const { return parts.front().map->range(id); }
  // The range of sub-block `index` of metacell id (MetacellMap::SubBlockRange), exact.
  ValueRange SubBlockRange(uint32_t id, int index) const;
  // (partition, record index) of metacell id's record, or nullopt for a constant metacell.
  std::optional<std::pair<size_t, uint64_t>> Locate(uint32_t id) const;

  // Receives metacell `id`'s record (valid during the call only), or nullptr for a constant
  // metacell (no brick holds it: its value is range(id).vmin).
  using MetacellSink = std::function<Status(uint32_t id, const char* record)>;
  // Hands every metacell of `ids` to `sink` once, in any order: the constant ones first, then each
  // partition's records in file order — those of chunks still in `chunks`, then the others, their
  // chunks read whole as coalesced ranges with requests in flight and kept in `chunks`. A record that
  // is not the metacell its map names is corruption (one line naming the file).
  Status ReadMetacells(std::span<const uint32_t> ids, const MetacellSink& sink) const;
  // The same for one metacell.
  Status ReadMetacell(uint32_t id, const MetacellSink& sink) const;

  // Bytes read from all brick files since opening.
  uint64_t bytes_read() const;
};

// Opens `timestep` of the store at `store` (plain or partitioned; every partition's step checked
// against the top catalog). One-line errors: not a store, no such step, damaged files (naming them),
// a step of an earlier version that has neither a metacell map nor block files.
Result<std::unique_ptr<StepMetacells>> OpenStepMetacells(FileSystem* fs, const std::string& store, int64_t timestep,
                                                         const FileOptions& brick_file_options = {});
// The same for the store as `partitioned` lists it (its catalog as read then: a Step's snapshot).
Result<std::unique_ptr<StepMetacells>> OpenStepMetacells(FileSystem* fs, const PartitionedStore& partitioned,
                                                         int64_t timestep, const FileOptions& brick_file_options = {});

}  // namespace voxstore::index
