// IngestTimeStep: turns one volume into a published time step of a store (dissertation §4.2,
// §4.5): metacells → compact interval tree → brick file laid out in the tree's record order →
// index blob and metacell map (index/spatial/metacell_map.h: the BONO tree over all metacells and
// where each stored one lies, which is all a renderer or a box read-back needs beside the bricks),
// the value histogram (counted from the records as they are written, index/step/step_histogram.h)
// and the gradient-magnitude ranges (index/step/gradient_ranges.h, from the first pass) → atomic
// publish in the catalog.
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
// or killed ingest leaves every published step intact (storage/store/catalog.h); a failed or
// cancelled one also removes its step directory (bucket files included) before returning.
// Thread safety: any number of ingests, in any processes, may write one store at once (the catalog's
// store lock orders their publishes). The FileSystem, source and progress are not owned.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "index/compact_interval_tree.h"
#include "index/spatial/value_range.h"
#include "index/step/step_histogram.h"
#include "voxstore/progress.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "storage/store/brick_file_writer.h"
#include "storage/metacell/metacell_grid.h"
#include "storage/store/catalog.h"
#include "voxstore/store.h"
#include "voxstore/volume_source.h"

namespace voxstore::index {

// File names inside a step directory (and index::kMetacellMapFileName).
inline constexpr char kBricksFileName[] = "bricks";
inline constexpr char kIndexFileName[] = "index";
inline constexpr char kIndexBlobKind[] = "cit";

// Memory an ingest of a volume of this shape needs whatever its records (encoder slices, intervals,
// the id → position table, write buffers). A budget must exceed it by kMinIngestRecordBytes.
uint64_t IngestFixedMemoryBytes(const VolumeInfo& info, int metacell_size);
inline constexpr uint64_t kMinIngestRecordBytes = 64u << 10;

// Ingests `source` as `timestep` into the store at `store_dir`, creating the store when it does not
// exist (its grid, type, metacell size and compression come from the source and options; an
// existing store must match them: one-line error otherwise).
Result<IngestResult> IngestTimeStep(FileSystem* fs, const std::string& store_dir, int64_t timestep,
                                    VolumeSource* source, const IngestOptions& options, Progress* progress);

// --- The stages of IngestTimeStep, shared with the partitioned ingest (index/step/partitioned_ingest.h).

// Checks the grid against the metacell size and `timestep` against 0..kMaxTimestep (one-line errors).
Status ValidateIngestInput(const VolumeInfo& info, int64_t timestep, const IngestOptions& options);

// The stored (non-constant) metacells of one pass over a source.
struct IngestRecords {
  std::vector<MetacellInterval> intervals;  // in id order
  std::vector<ValueRange> ranges;           // every metacell's (vmin, vmax), constant ones too, by id
  std::vector<char> sub_blocks;             // the stored ones' sub-block ranges (index/spatial/metacell_map.h), by id
  std::vector<ValueRange> gradient_ranges;  // every metacell's gradient-magnitude range, by id
  std::vector<char> records;                // their records, same order; empty when they did not fit
  bool records_fit = true;                  // false: the records exceeded record_budget (external path)
};
// The first pass: every stored metacell's interval, and its record while they fit in record_budget;
// every metacell's range and gradient-magnitude range.
Status ReadStoredMetacells(VolumeSource* source, const MetacellGrid& grid, ScalarType type, uint64_t record_budget,
                           int threads, Progress* progress, IngestRecords* out);

// Receives records in final order: `n` records for positions [first, first + n) of `order`, in
// increasing position.
using PositionedRecordSink = std::function<Status(uint64_t first, const char* records, uint64_t n)>;
// In-memory path: hands the records of the ids in `order` (a subset of those in `records`) to `sink`.
Status WriteInRecordOrder(const std::vector<char>& records, uint64_t total_metacells,
                          const std::vector<uint32_t>& order, size_t record_bytes, const PositionedRecordSink& sink);
// External path: a second pass over `source` distributes the records of the ids in `order` into bucket
// files in `dir` by final position; each bucket is then permuted in memory, handed to `sink` and removed.
Status WriteExternally(FileSystem* fs, VolumeSource* source, const MetacellGrid& grid, ScalarType type,
                       const std::vector<uint32_t>& order, uint64_t record_budget, const std::string& dir,
                       int threads, Progress* progress, const PositionedRecordSink& sink, uint64_t* bucket_count);
// The histogram of the step that `pass` read, with its constant metacells counted: the records
// handed to the sinks are to be added (AddRecords) as they are written.
StepHistogramBuilder StartStepHistogram(const MetacellGrid& grid, ScalarType type, const IngestRecords& pass,
                                        int threads);
// The brick file layout of a step (chunk size, compression).
BrickFileOptions StepBrickFileOptions(const IngestOptions& options, size_t record_bytes);
// Writes the step's index blob, metacell map (from the first pass's ranges and sub-block ranges,
// compressed as options says the bricks are), gradient ranges and histogram into step.path, and
// returns the entry to publish.
Result<TimeStepEntry> FinishStepFiles(FileSystem* fs, const StepWriter& step, const CompactIntervalTree& tree,
                                      uint64_t standard_index_bytes, const BrickFileSummary& bricks,
                                      const MetacellGrid& grid, ScalarType type, const IngestRecords& pass,
                                      const StepHistogram& histogram, const IngestOptions& options);

}  // namespace voxstore::index
