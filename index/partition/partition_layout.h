// PartitionLayout: where the sub-stores of a partitioned store live (docs/store_format.md,
// "Partitioned stores").
//
// A partitioned store S has the top catalog S/catalog.json (StoreDescription::partitions = p) and
// S/partitions.json, which names the p partition directories in rank order. Each partition
// directory is a complete plain store (its own catalog.json, step directories, brick files, compact
// interval trees), so each can sit on a different node's local disk. Directories are recorded as
// given: a relative one is relative to S (the default is S/part-NNN), an absolute one is used as is.
// Every time step entry of the top catalog and of each partition carries the same ingest token
// (stats key kIngestTokenKey), which readers compare to detect an interrupted ingest.
// Thread safety: plain values and pure functions over a FileSystem.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "storage/store/catalog.h"

namespace voxstore::index {

inline constexpr char kPartitionLayoutFileName[] = "partitions.json";
// Key of TimeStepStats::extra holding a step's ingest token (an integer below 2^53, exact in a double).
inline constexpr char kIngestTokenKey[] = "ingest_token";

struct PartitionLayout {
  std::string store_dir;          // S
  std::vector<std::string> dirs;  // as recorded, one per rank

  int partitions() const { return static_cast<int>(dirs.size()); }
  // The path of partition r's store: dirs[r] when absolute, else S/dirs[r].
  std::string PartitionPath(int r) const;
};

// "part-003".
std::string DefaultPartitionDirName(int rank);

// Writes S/partitions.json atomically. REQUIRES: layout.dirs not empty, no empty name.
Status WritePartitionLayout(FileSystem* fs, const PartitionLayout& layout);
// Reads S/partitions.json: "S: partitioned store without partitions.json", or one line naming the
// file and field for malformed contents.
Result<PartitionLayout> ReadPartitionLayout(FileSystem* fs, const std::string& store_dir);

// The ingest token of a step entry, or nullopt when it has none.
std::optional<uint64_t> IngestToken(const TimeStepEntry& entry);
// A fresh token (random, below 2^53).
uint64_t NewIngestToken();

}  // namespace voxstore::index
