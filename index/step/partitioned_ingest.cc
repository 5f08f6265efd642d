#include "index/step/partitioned_ingest.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>
#include <utility>

#include "index/partition/partition_layout.h"
#include "index/partition/span_space_striping.h"
#include "index/standard_interval_tree_model.h"

namespace voxstore::index {
namespace {

Status ValidatePartitionOptions(const PartitionOptions& po) {
  if (po.partitions < 2) {
    return Status::InvalidArgument("--partitions " + std::to_string(po.partitions) +
                                   ": a partitioned store needs at least 2 partitions");
  }
  if (po.dirs.empty()) return Status::Ok();
  if (static_cast<int>(po.dirs.size()) != po.partitions) {
    return Status::InvalidArgument("--partition-dirs: " + std::to_string(po.dirs.size()) + " directories for " +
                                   std::to_string(po.partitions) + " partitions");
  }
  if (std::set<std::string>(po.dirs.begin(), po.dirs.end()).size() != po.dirs.size() ||
      std::count(po.dirs.begin(), po.dirs.end(), "") > 0) {
    return Status::InvalidArgument("--partition-dirs: expected distinct, non-empty directories");
  }
  return Status::Ok();
}

// The store's partitions.json: the recorded one (which `dirs`, when given, must equal), or a new one.
// REQUIRES: ValidatePartitionOptions(po) is OK.
Result<PartitionLayout> PrepareLayout(FileSystem* fs, const std::string& store_dir, const PartitionOptions& po) {
  if (fs->FileExists(JoinPath(store_dir, kPartitionLayoutFileName))) {
    VOXSTORE_ASSIGN_OR_RETURN(PartitionLayout layout, ReadPartitionLayout(fs, store_dir));
    if (layout.partitions() != po.partitions || (!po.dirs.empty() && layout.dirs != po.dirs)) {
      return Status::InvalidArgument("store " + store_dir + ": its " + std::string(kPartitionLayoutFileName) +
                                     " records other partition directories than requested");
    }
    return layout;
  }
  PartitionLayout layout{store_dir, po.dirs};
  if (layout.dirs.empty()) {
    for (int r = 0; r < po.partitions; ++r) layout.dirs.push_back(DefaultPartitionDirName(r));
  }
  VOXSTORE_RETURN_IF_ERROR(WritePartitionLayout(fs, layout));
  return layout;
}

// Figures of the whole step over all its stored metacells.
void CountDistinct(const std::vector<MetacellInterval>& intervals, TimeStepStats* stats) {
  std::vector<std::pair<double, double>> pairs;
  std::vector<double> endpoints;
  pairs.reserve(intervals.size());
  endpoints.reserve(2 * intervals.size());
  for (const MetacellInterval& iv : intervals) {
    pairs.emplace_back(iv.vmin, iv.vmax);
    endpoints.push_back(iv.vmin);
    endpoints.push_back(iv.vmax);
  }
  std::sort(pairs.begin(), pairs.end());
  std::sort(endpoints.begin(), endpoints.end());
  stats->distinct_intervals = static_cast<uint64_t>(std::unique(pairs.begin(), pairs.end()) - pairs.begin());
  stats->distinct_endpoints = static_cast<uint64_t>(std::unique(endpoints.begin(), endpoints.end()) - endpoints.begin());
}

// Brick files of the partitions, written one after another in rank order.
class PartitionBrickWriters {
 public:
  PartitionBrickWriters(FileSystem* fs, const std::vector<StepWriter>& steps, uint32_t record_bytes,
                        const BrickFileOptions& options)
      : fs_(fs), steps_(steps), record_bytes_(record_bytes), options_(options) {}

  // Finishes the current partition's file and every one before `rank`, then opens `rank`'s.
  Status Open(int rank) {
    while (current_ < rank) {
      if (writer_) {
        VOXSTORE_ASSIGN_OR_RETURN(BrickFileSummary s, writer_->Finish());
        summaries_.push_back(s);
        writer_.reset();
      }
      ++current_;
      if (current_ < static_cast<int>(steps_.size())) {
        VOXSTORE_ASSIGN_OR_RETURN(writer_, BrickFileWriter::Create(fs_, JoinPath(steps_[current_].path, kBricksFileName),
                                                                   record_bytes_, options_));
      }
    }
    return Status::Ok();
  }
  Status Append(const char* records, uint64_t n) { return writer_->Append(records, n); }
  // Finishes every remaining file; the summaries by rank.
  Result<std::vector<BrickFileSummary>> Finish() {
    VOXSTORE_RETURN_IF_ERROR(Open(static_cast<int>(steps_.size())));
    return std::move(summaries_);
  }

 private:
  FileSystem* fs_;
  const std::vector<StepWriter>& steps_;
  uint32_t record_bytes_;
  BrickFileOptions options_;
  int current_ = -1;
  std::unique_ptr<BrickFileWriter> writer_;
  std::vector<BrickFileSummary> summaries_;
};

}  // namespace

uint64_t PartitionedIngestFixedMemoryBytes(const VolumeInfo& info, int metacell_size) {
  const MetacellGrid grid(info.dims, metacell_size);
  return IngestFixedMemoryBytes(info, metacell_size) +
         static_cast<uint64_t>(grid.total()) * (2 * sizeof(MetacellInterval) + sizeof(uint32_t));
}

Result<PartitionedIngestResult> IngestPartitionedTimeStep(FileSystem* fs, const std::string& store_dir,
                                                          int64_t timestep, VolumeSource* source,
                                                          const IngestOptions& options,
                                                          const PartitionOptions& partition_options,
                                                          Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (progress == nullptr) progress = NoProgress();
  const VolumeInfo& info = source->info();
  VOXSTORE_RETURN_IF_ERROR(ValidateIngestInput(info, timestep, options));
  VOXSTORE_RETURN_IF_ERROR(ValidatePartitionOptions(partition_options));
  const int p = partition_options.partitions;
  const MetacellGrid grid(info.dims, options.metacell_size);
  const ScalarType type = info.type;
  const size_t rb = grid.RecordBytes(type);
  const uint64_t fixed = PartitionedIngestFixedMemoryBytes(info, options.metacell_size) + source->MemoryBytes();
  if (options.memory_budget < fixed + kMinIngestRecordBytes) {
    return Status::InvalidArgument("memory budget " + std::to_string(options.memory_budget >> 20) + " MiB: a " +
                                   DimsToString(info.dims) + " volume in " + std::to_string(p) +
                                   " partitions needs at least " +
                                   std::to_string((fixed + kMinIngestRecordBytes + (1 << 20) - 1) >> 20) + " MiB");
  }
  const uint64_t record_budget = options.memory_budget - fixed;

  VOXSTORE_ASSIGN_OR_RETURN(Catalog top, Catalog::Create(fs, store_dir, StoreDescription{info, options.metacell_size, p,
                                                                                         options.compression}));
  Result<PartitionLayout> prepared = Status::Cancelled("");
  {  // two ingests creating one store write partitions.json once
    VOXSTORE_ASSIGN_OR_RETURN(StoreLock creating, top.LockStore());
    prepared = PrepareLayout(fs, store_dir, partition_options);
  }
  VOXSTORE_ASSIGN_OR_RETURN(PartitionLayout layout, std::move(prepared));
  std::vector<Catalog> parts;
  std::vector<StepWriter> steps;
  for (int r = 0; r < p; ++r) {
    const std::string path = layout.PartitionPath(r);
    auto part = Catalog::Create(fs, path, StoreDescription{info, options.metacell_size, 1, options.compression});
    if (!part.ok()) return part.status().WithContext("partition " + std::to_string(r));
    parts.push_back(std::move(*part));
    VOXSTORE_ASSIGN_OR_RETURN(StepWriter step, parts.back().BeginStep(timestep));
    steps.push_back(std::move(step));
  }
  VOXSTORE_ASSIGN_OR_RETURN(StepWriter top_step, top.BeginStep(timestep));

  PartitionedIngestResult result;
  result.input_bytes = static_cast<uint64_t>(info.TotalBytes());
  result.token = NewIngestToken();
  IngestRecords pass;
  VOXSTORE_RETURN_IF_ERROR(ReadStoredMetacells(source, grid, type, record_budget, options.threads, progress, &pass));
  result.external = !pass.records_fit;

  TimeStepEntry top_entry;
  top_entry.timestep = timestep;
  top_entry.directory = top_step.directory;
  CountDistinct(pass.intervals, &top_entry.stats);
  top_entry.stats.standard_index_bytes = ModelStandardIntervalTree(pass.intervals, type).bytes;
  std::vector<std::vector<MetacellInterval>> striped = StripeIntervals(pass.intervals, p);
  std::vector<MetacellInterval>().swap(pass.intervals);
  const BrickFileOptions brick_options = StepBrickFileOptions(options, rb);
  std::vector<CompactIntervalTree> trees;
  std::vector<uint64_t> standard_bytes;
  for (auto& intervals : striped) {
    standard_bytes.push_back(ModelStandardIntervalTree(intervals, type).bytes);
    trees.push_back(CompactIntervalTree::Build(std::move(intervals), type, brick_options.records_per_chunk));
  }
  striped.clear();

  PartitionBrickWriters writers(fs, steps, static_cast<uint32_t>(rb), brick_options);
  // The whole step's histogram (every partition's records pass through `append`), in every partition.
  StepHistogramBuilder histogram = StartStepHistogram(grid, type, pass, options.threads);
  auto append = [&](const char* records, uint64_t n) {
    VOXSTORE_RETURN_IF_ERROR(histogram.AddRecords(records, n));
    return writers.Append(records, n);
  };
  if (result.external) {
    // One global order, partition after partition; positions map back to (partition, position).
    std::vector<uint32_t> order;
    std::vector<uint64_t> ends;
    for (const auto& tree : trees) {
      order.insert(order.end(), tree.RecordOrder().begin(), tree.RecordOrder().end());
      ends.push_back(order.size());
    }
    int rank = -1;
    const PositionedRecordSink dispatch = [&](uint64_t first, const char* records, uint64_t n) -> Status {
      while (n > 0) {
        while (rank < 0 || first >= ends[static_cast<size_t>(rank)]) VOXSTORE_RETURN_IF_ERROR(writers.Open(++rank));
        const uint64_t take = std::min<uint64_t>(n, ends[static_cast<size_t>(rank)] - first);
        VOXSTORE_RETURN_IF_ERROR(append(records, take));
        records += take * rb;
        first += take;
        n -= take;
      }
      return Status::Ok();
    };
    VOXSTORE_RETURN_IF_ERROR(WriteExternally(fs, source, grid, type, order, record_budget, top_step.path,
                                             options.threads, progress, dispatch, &result.buckets));
  } else {
    for (int r = 0; r < p; ++r) {
      VOXSTORE_RETURN_IF_ERROR(writers.Open(r));
      VOXSTORE_RETURN_IF_ERROR(WriteInRecordOrder(
          pass.records, static_cast<uint64_t>(grid.total()), trees[static_cast<size_t>(r)].RecordOrder(), rb,
          [&](uint64_t, const char* records, uint64_t n) { return append(records, n); }));
    }
    std::vector<char>().swap(pass.records);
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::vector<BrickFileSummary> bricks, writers.Finish());

  for (int r = 0; r < p; ++r) {
    const size_t i = static_cast<size_t>(r);
    auto entry = FinishStepFiles(fs, steps[i], trees[i], standard_bytes[i], bricks[i], grid, type, pass,
                                 histogram.histogram(), options);
    if (!entry.ok()) return entry.status().WithContext("partition " + std::to_string(r));
    entry->stats.extra[kIngestTokenKey] = static_cast<double>(result.token);
    TimeStepStats& s = top_entry.stats;
    s.metacells += entry->stats.metacells;
    s.index_bytes += entry->stats.index_bytes;
    s.data_bytes += entry->stats.data_bytes;
    s.raw_bytes += entry->stats.raw_bytes;
    s.record_bytes = entry->stats.record_bytes;
    result.partition_entries.push_back(std::move(*entry));
  }
  // The top store's lock is held from the first partition's publish to the top one's, so two
  // ingests of this step publish one after the other and every partition ends with one token.
  VOXSTORE_ASSIGN_OR_RETURN(StoreLock publishing, top.LockStore());
  for (int r = 0; r < p; ++r) {
    const size_t i = static_cast<size_t>(r);
    VOXSTORE_RETURN_IF_ERROR(parts[i].PublishStep(result.partition_entries[i], &steps[i])
                                 .WithContext("partition " + std::to_string(r)));
  }
  top_entry.stats.extra[kIngestTokenKey] = static_cast<double>(result.token);
  VOXSTORE_RETURN_IF_ERROR(top.PublishStep(top_entry, &top_step, &publishing));

  result.entry = top_entry;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace voxstore::index
