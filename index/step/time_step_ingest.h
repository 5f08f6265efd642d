// IngestTimeStep: turns one volume into a published time step of a store (dissertation §4.2,
// §4.5): metacells → compact interval tree → brick file laid out in the tree's record order →
// index blob → atomic publish in the catalog.
//
// Two paths, chosen by the memory budget:
//  - in memory: the first pass over the source keeps the non-constant records while they fit in
//    the budget; the tree is built and the records are written in record order. One read of the source.
//  - external (the input's records exceed the budget): the first pass keeps only the intervals;
//    a second pass distributes every record into bucket files by its final position (each bucket
//    holds a contiguous range of positions and fits in the budget), then each bucket is read,
//    permuted in memory and appended to the brick file. A distribution sort: the source is read
//    twice, the records written twice and read once more, and peak memory stays near the budget.
// The step's files are written into a fresh step directory and published atomically, so a failed
// or killed ingest leaves every published step intact (storage/store/catalog.h).
// Thread safety: one ingest per store at a time. The FileSystem, source and progress are not owned.
#pragma once

#include <cstdint>
#include <string>

#include "storage/base/progress.h"
#include "storage/base/status.h"
#include "storage/file_system.h"
#include "storage/store/brick_file_writer.h"
#include "storage/store/catalog.h"
#include "storage/volume_source.h"

namespace voxstore::index {

// File names inside a step directory.
inline constexpr char kBricksFileName[] = "bricks";
inline constexpr char kIndexFileName[] = "index";
inline constexpr char kIndexBlobKind[] = "cit";

struct IngestOptions {
  int metacell_size = 8;                       // m: 4, 8 or 16 (fixed per store)
  Compression compression = Compression::kNone;  // per chunk (fixed per store)
  int zstd_level = 3;
  uint64_t memory_budget = uint64_t{2} << 30;  // bytes of memory the ingest may use
  int threads = 0;                             // 0 = all hardware threads
  bool blocks = true;  // also write the renderer's block files (4³ and 8³ cells; storage/blocks/)
};

struct IngestResult {
  TimeStepEntry entry;       // what was published
  uint64_t input_bytes = 0;  // bytes of samples in the input volume
  double seconds = 0;        // wall time of the whole ingest
  bool external = false;     // the external (bucketed) path was taken
  uint64_t buckets = 0;      // bucket files of the external path
};

// Memory an ingest of a volume of this shape needs whatever its records (encoder slices, intervals,
// the id → position table, write buffers). A budget must exceed it by kMinIngestRecordBytes.
uint64_t IngestFixedMemoryBytes(const VolumeInfo& info, int metacell_size);
inline constexpr uint64_t kMinIngestRecordBytes = 64u << 10;

// Ingests `source` as `timestep` into the store at `store_dir`, creating the store when it does not
// exist (its grid, type, metacell size and compression come from the source and options; an
// existing store must match them: one-line error otherwise).
Result<IngestResult> IngestTimeStep(FileSystem* fs, const std::string& store_dir, int64_t timestep,
                                    VolumeSource* source, const IngestOptions& options, Progress* progress);

}  // namespace voxstore::index
