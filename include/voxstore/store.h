// Store: a voxstore store on disk — a time series of one volume's grid, laid out for isosurface
// queries (span space) and rendering (metacells located in space). Create or open one, ingest time
// steps into it from any VolumeSource, list and describe them, verify their checksums, and open one
// step (Step) to query, render or read boxes back from.
//
//   auto store = voxstore::Store::Create("scan.vox");
//   if (!store.ok()) { ...store.status().message()... }
//   auto source = voxstore::OpenVolumeSource(voxstore::DefaultFileSystem(), {.path = "scan.nhdr"});
//   auto ingested = (*store)->Ingest(0, source->get(), voxstore::IngestOptions{});
//   auto step = (*store)->OpenStep(0);   // a std::shared_ptr<const voxstore::Step>
//
// The Store owns the on-disk layout (docs/store_format.md): callers name a directory and time steps,
// never files. A store's dataset (grid, sample type, spacing, metacell size, partitions,
// compression) is fixed by its first ingest; every later ingest must match it.
//
// Durability: a step becomes visible only when it is complete and synced (an atomic replace of the
// catalog), so a failed, cancelled or killed ingest leaves every published step intact and readable
// and removes its own unfinished files. Replacing a step publishes a new generation; a Step opened
// before the replace keeps reading the files it opened.
//
// Errors: every failure is a non-OK Status whose message is one line naming the store, step or file
// and what was expected (Status::Code says which kind: kNotFound for a missing store or step,
// kCorruption for a damaged file, kCancelled when a Progress asked to stop, ...).
//
// Thread safety: a Store may be used from many threads at once, and any number of processes may
// ingest into and read one store at once (a lock file orders their publishes). A Step is immutable
// and may be shared by many threads and outlive its Store. The FileSystem is not owned and must
// outlive the Store and every Step opened from it.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/file_system.h"
#include "voxstore/progress.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/volume_source.h"

namespace voxstore {

// How a store's data chunks are compressed (fixed per store).
enum class Compression : uint8_t {  // stored on disk; never renumber
  kNone = 0,
  kZstd = 1,
};

// "none", "zstd".
std::string_view CompressionName(Compression compression);
// Parses the names above; nullopt for anything else.
std::optional<Compression> ParseCompression(std::string_view name);

// The dataset a store holds; fixed by its first ingest.
struct StoreDescription {
  VolumeInfo volume;  // dims, sample type, spacing
  int metacell_size = 8;
  int partitions = 1;
  Compression compression = Compression::kNone;
  bool operator==(const StoreDescription& o) const {
    return volume.dims == o.volume.dims && volume.type == o.volume.type && volume.spacing == o.volume.spacing &&
           metacell_size == o.metacell_size && partitions == o.partitions && compression == o.compression;
  }
};

// Figures of one time step (the `info` table; dissertation Table 4.1).
struct TimeStepStats {
  uint64_t metacells = 0;             // stored (non-constant) metacells
  uint64_t distinct_intervals = 0;    // distinct (vmin, vmax) pairs, Table 4.1's N
  uint64_t distinct_endpoints = 0;    // distinct values among all vmin and vmax
  uint64_t index_bytes = 0;           // compact interval tree
  uint64_t standard_index_bytes = 0;  // standard interval tree, for comparison
  uint64_t data_bytes = 0;            // bytes of the step's data files on disk
  uint64_t raw_bytes = 0;             // the same records uncompressed
  uint64_t record_bytes = 0;          // bytes of one metacell record
  std::map<std::string, double> extra;  // free-form figures filled by the ingest
  bool operator==(const TimeStepStats&) const = default;
};

// One published time step as the catalog lists it.
struct TimeStepEntry {
  int64_t timestep = 0;
  std::string directory;  // where its files are inside the store (informational), e.g. "t000003-000002"
  TimeStepStats stats;
  bool operator==(const TimeStepEntry&) const = default;
};

struct IngestOptions {
  int metacell_size = 8;                         // m: 4, 8 or 16 (fixed per store)
  Compression compression = Compression::kNone;  // per chunk (fixed per store)
  int zstd_level = 3;
  uint64_t memory_budget = uint64_t{2} << 30;    // bytes of memory the ingest may use
  int threads = 0;                               // 0 = all hardware threads
  // Span-space partitions p, one per MPI rank (fixed per store); 1 = a plain store.
  int partitions = 1;
  // With p >= 2: the p partition directories, relative to the store or absolute (the first
  // ingest records them); empty = STORE/part-000 … .
  std::vector<std::string> partition_dirs;
};

struct IngestResult {
  TimeStepEntry entry;       // what was published (figures summed over partitions)
  uint64_t input_bytes = 0;  // bytes of samples in the input volume
  double seconds = 0;        // wall time of the whole ingest
  bool external = false;     // the records exceeded the memory budget: sorted through bucket files
  uint64_t buckets = 0;      // bucket files of that path
  std::vector<uint64_t> partition_metacells;  // stored metacells per partition (empty for a plain store)
};

// A published step with what it occupies on disk.
struct StepInfo {
  TimeStepEntry entry;
  std::map<std::string, uint64_t> file_bytes;  // bytes of each of its files, by name, summed over partitions
  uint64_t bytes = 0;                          // all of them
  std::vector<uint64_t> partition_metacells;   // stored metacells per partition (empty for a plain store)
};

// What `voxstore info` shows.
struct StoreInfo {
  StoreDescription description;
  std::vector<std::string> partition_paths;  // a partitioned store's partition directories, by rank
  std::vector<StepInfo> steps;               // the steps asked for, by increasing time step
  uint64_t catalog_bytes = 0;                // the catalogs (and partition layout) on disk
  uint64_t index_bytes = 0;                  // the indexes of every step
  uint64_t store_bytes = 0;                  // everything the store holds on disk
};

// "0..3", "0, 2, 5", "4", "none": time steps as error messages and `info` list them.
std::string DescribeTimesteps(const std::vector<int64_t>& steps);

// A half-open box of voxels: [lo, hi) per axis (x, y, z).
struct VoxelBox {
  std::array<int64_t, 3> lo{}, hi{};
};

// "x0,y0,z0:x1,y1,z1" → VoxelBox; one-line errors ("--box '...': expected x0,y0,z0:x1,y1,z1").
Result<VoxelBox> ParseVoxelBox(const std::string& text);

// The value histogram of one time step, recorded by its ingest: every voxel counted once (the
// one-voxel overlap of neighbouring metacells is not counted twice; metacells of one value count).
// Bin i counts the samples v with i == min(counts.size() − 1, floor((v − bin_lo) / bin_width)),
// evaluated in double (bin_width 0: one bin). The bins:
//  - uint8: 256, one per value (bin_lo 0, bin_width 1);
//  - uint16, int16: one per value over [min, max] when that span holds at most 4096 values, else
//    4096 or fewer bins of a whole number of values each (bin_lo = min, bin_width =
//    ceil((max − min + 1) / 4096));
//  - float32: 4096 bins of equal width over [min, max] (bin_lo = min, bin_width = (max − min) / 4096),
//    the last one closed at max.
struct StepHistogram {
  double min = 0, max = 0;  // the smallest and largest sample of the step
  double bin_lo = 0, bin_width = 0;
  std::vector<uint64_t> counts;
  uint64_t total() const {  // nx · ny · nz
    uint64_t n = 0;
    for (uint64_t c : counts) n += c;
    return n;
  }
  bool operator==(const StepHistogram&) const = default;
};

// One published time step, opened: the handle that queries (voxstore/query.h) and renderers
// (voxstore/render.h) take. What it reads and keeps open inside is the Store's business. Files are
// opened when first needed (a rank of a partitioned store opens only its own partition).
// Immutable; thread-safe.
class Step {
 public:
  virtual ~Step() = default;
  virtual int64_t timestep() const = 0;
  // The step's grid, sample type and spacing.
  virtual const VolumeInfo& info() const = 0;
  virtual const StoreDescription& description() const = 0;
  virtual const TimeStepEntry& entry() const = 0;
  // The exact voxels of `box` (0 <= lo < hi <= dims per axis) as a VolumeSource, read from the
  // bricks (and, for metacells of one value, from the recorded value). The source keeps the step's
  // files open. kUnsupported for a step written by an earlier voxstore (ingest it again).
  virtual Result<std::unique_ptr<VolumeSource>> ReadBox(const VoxelBox& box) const = 0;
  // The step's value histogram, read from the small file its ingest wrote (no pass over the data).
  // kNotFound "... no histogram recorded ..." for a step written by an earlier voxstore (ingest it
  // again to record one); kCorruption naming the file when it is damaged.
  virtual Result<StepHistogram> Histogram() const = 0;
};

struct OpenStepOptions {
  // How the step's bricks are read: FileOptions{.direct_io = true} bypasses the page cache
  // (queries' default in the CLI), {.use_mmap = true} maps them, {} is buffered.
  FileOptions brick_io;
};

class Store {
 public:
  // Opens the store in `dir`: kNotFound "S: not a voxstore store (no catalog.json)" when there is
  // none; one line naming the file for a damaged catalog. `fs` null = DefaultFileSystem().
  static Result<std::unique_ptr<Store>> Open(const std::string& dir, FileSystem* fs = nullptr);
  // The store in `dir`, existing or not yet (the directory is created by the first ingest, which
  // fixes the dataset). Reads nothing: an existing store is checked by each Ingest, under the
  // store's lock, so several processes may create one store at once.
  static Result<std::unique_ptr<Store>> Create(const std::string& dir, FileSystem* fs = nullptr);

  virtual ~Store() = default;
  virtual const std::string& path() const = 0;

  // Ingests `source` as time step `timestep` (0 … 999999), adding it or replacing the published one.
  // The store's dataset must match the source's grid and `options`' layout (one line otherwise).
  // `progress` (may be null) is told the work and may cancel it: then kCancelled, and nothing changed.
  virtual Result<IngestResult> Ingest(int64_t timestep, VolumeSource* source, const IngestOptions& options,
                                      Progress* progress = nullptr) = 0;

  // The dataset; kNotFound while nothing has been ingested. Re-read from disk (other writers).
  virtual Result<StoreDescription> Describe() const = 0;
  // The published time steps, increasing (empty while nothing has been ingested).
  virtual Result<std::vector<int64_t>> Timesteps() const = 0;
  // Every published step, or only `timestep` (kNotFound "store S: no time step 7 (has 0..3)").
  virtual Result<StoreInfo> Info(std::optional<int64_t> timestep = std::nullopt) const = 0;
  // Re-reads every chunk and index of every step (or only `timestep`), in every partition, and
  // checks their checksums and ingest tokens: OK, or one line naming the first damaged file.
  virtual Status Verify(std::optional<int64_t> timestep = std::nullopt) const = 0;

  // Opens a published step: kNotFound "store S: no time step 7 (has 0..3)" when it is not.
  virtual Result<std::shared_ptr<const Step>> OpenStep(int64_t timestep, const OpenStepOptions& options = {}) const = 0;
};

}  // namespace voxstore
