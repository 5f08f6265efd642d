#include "index/step/time_step_ingest.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "index/compact_interval_tree.h"
#include "index/standard_interval_tree_model.h"
#include "index/spatial/metacell_map.h"
#include "index/step/gradient_ranges.h"
#include "storage/base/endian.h"
#include "storage/metacell/metacell_encoder.h"
#include "storage/metacell/metacell_record.h"
#include "storage/store/blob_file.h"

namespace voxstore::index {
namespace {

constexpr uint32_t kNoPosition = std::numeric_limits<uint32_t>::max();
constexpr size_t kBucketPositionBytes = sizeof(uint32_t);
// Write buffer of each bucket file (external path).
constexpr uint64_t kMinBucketBufferBytes = 4 << 10;
constexpr uint64_t kMaxBucketBufferBytes = 256 << 10;
// Target chunk sizes of the brick file.
constexpr size_t kUncompressedChunkBytes = 16 << 10;
constexpr size_t kCompressedChunkBytes = 64 << 10;
// Brick writer buffers, chunk staging and compression contexts.
constexpr uint64_t kWriterBytes = 12u << 20;

}  // namespace

uint64_t IngestFixedMemoryBytes(const VolumeInfo& info, int metacell_size) {
  const MetacellGrid grid(info.dims, metacell_size);
  const Dims g = grid.counts();
  const uint64_t encoder = static_cast<uint64_t>(grid.m() + 2) * static_cast<uint64_t>(info.SliceBytes()) +
                           static_cast<uint64_t>(g.x * g.y) * grid.RecordBytes(info.type);
  // An interval, the id → position table and the range kept for the metacell map (whose writer
  // needs another id → record table).
  const uint64_t per_metacell = sizeof(MetacellInterval) + sizeof(uint32_t) + sizeof(ValueRange) + sizeof(uint32_t) +
                                static_cast<uint64_t>(SubBlockCount(metacell_size)) * 2 * ScalarSize(info.type);
  // The gradient ranges' builder (a layer and a plane) and the histogram's bins and tables.
  const uint64_t summaries = GradientRangeBuilder::MemoryBytes(grid, info.type) + sizeof(ValueRange) * grid.total() +
                             (uint64_t{1} << 20);
  return encoder + static_cast<uint64_t>(grid.total()) * per_metacell + summaries + kWriterBytes;
}

Status ReadStoredMetacells(VolumeSource* source, const MetacellGrid& grid, ScalarType type, uint64_t record_budget,
                           int threads, Progress* progress, IngestRecords* out) {
  const size_t rb = grid.RecordBytes(type);
  out->ranges.resize(static_cast<size_t>(grid.total()));
  const size_t sub_bytes = static_cast<size_t>(SubBlockCount(grid.m())) * 2 * ScalarSize(type);
  GradientRangeBuilder gradients(grid, type, threads);
  VOXSTORE_RETURN_IF_ERROR(ForEachMetacellLayer(
      source, grid, progress,
      [&](int64_t layer, const char* records, size_t count) -> Status {
        VOXSTORE_RETURN_IF_ERROR(gradients.AddLayer(layer, records, count));
        for (size_t i = 0; i < count; ++i) {
          const char* r = records + i * rb;
          const MetacellInterval interval = RecordInterval(r, type);
          out->ranges[interval.id] = {static_cast<float>(interval.vmin), static_cast<float>(interval.vmax)};
          if (interval.vmin == interval.vmax) continue;
          out->intervals.push_back(interval);
          out->sub_blocks.resize(out->sub_blocks.size() + sub_bytes);
          EncodeSubBlockRanges(r, grid, type, out->sub_blocks.data() + out->sub_blocks.size() - sub_bytes);
          if (!out->records_fit) continue;
          if (out->records.size() + rb > record_budget) {
            out->records_fit = false;
            std::vector<char>().swap(out->records);  // give the memory back before pass two
            continue;
          }
          out->records.insert(out->records.end(), r, r + rb);
        }
        return Status::Ok();
      },
      MetacellEncodeOptions{.threads = threads}));
  VOXSTORE_ASSIGN_OR_RETURN(out->gradient_ranges, gradients.Finish());
  return Status::Ok();
}

StepHistogramBuilder StartStepHistogram(const MetacellGrid& grid, ScalarType type, const IngestRecords& pass,
                                        int threads) {
  ValueRange all;
  for (const ValueRange& r : pass.ranges) all.Extend(r);
  StepHistogramBuilder histogram(grid, type, all.vmin, all.vmax, threads);
  for (size_t id = 0; id < pass.ranges.size(); ++id) {
    if (pass.ranges[id].vmin == pass.ranges[id].vmax) histogram.AddConstant(static_cast<uint32_t>(id), pass.ranges[id].vmin);
  }
  return histogram;
}

Status WriteInRecordOrder(const std::vector<char>& records, uint64_t total_metacells,
                          const std::vector<uint32_t>& order, size_t rb, const PositionedRecordSink& sink) {
  std::vector<uint32_t> slot_of(total_metacells, kNoPosition);
  for (size_t slot = 0; slot * rb < records.size(); ++slot) {
    slot_of[RecordId(records.data() + slot * rb)] = static_cast<uint32_t>(slot);
  }
  constexpr size_t kStagingRecords = 4096;
  std::vector<char> staging;
  staging.reserve(kStagingRecords * rb);
  uint64_t first = 0;
  for (uint32_t id : order) {
    const char* r = records.data() + static_cast<size_t>(slot_of[id]) * rb;
    staging.insert(staging.end(), r, r + rb);
    if (staging.size() == kStagingRecords * rb) {
      VOXSTORE_RETURN_IF_ERROR(sink(first, staging.data(), kStagingRecords));
      first += kStagingRecords;
      staging.clear();
    }
  }
  return staging.empty() ? Status::Ok() : sink(first, staging.data(), staging.size() / rb);
}

Status WriteExternally(FileSystem* fs, VolumeSource* source, const MetacellGrid& grid, ScalarType type,
                       const std::vector<uint32_t>& order, uint64_t record_budget, const std::string& dir,
                       int threads, Progress* progress, const PositionedRecordSink& sink, uint64_t* bucket_count) {
  const size_t rb = grid.RecordBytes(type);
  std::vector<uint32_t> position_of(static_cast<size_t>(grid.total()), kNoPosition);
  for (size_t p = 0; p < order.size(); ++p) position_of[order[p]] = static_cast<uint32_t>(p);
  // Permuting a bucket holds it twice (as read, and placed): 2·rb + 4 bytes per record.
  const uint64_t per_bucket = std::max<uint64_t>(1, record_budget / (2 * rb + kBucketPositionBytes));
  const uint64_t buckets = (order.size() + per_bucket - 1) / per_bucket;
  // The buckets' write buffers share a quarter of the budget.
  const size_t buffer_bytes = static_cast<size_t>(
      std::clamp<uint64_t>(record_budget / 4 / buckets, kMinBucketBufferBytes, kMaxBucketBufferBytes));
  *bucket_count = buckets;
  auto bucket_path = [&](uint64_t b) { return JoinPath(dir, "bucket-" + std::to_string(b) + ".tmp"); };

  std::vector<std::unique_ptr<WritableFile>> files(buckets);
  for (uint64_t b = 0; b < buckets; ++b) {
    VOXSTORE_ASSIGN_OR_RETURN(files[b],
                              fs->NewWritableFile(bucket_path(b), FileOptions{.write_buffer_bytes = buffer_bytes}));
  }
  VOXSTORE_RETURN_IF_ERROR(ForEachMetacellLayer(
      source, grid, progress,
      [&](int64_t, const char* records, size_t count) -> Status {
        char pos_bytes[kBucketPositionBytes];
        for (size_t i = 0; i < count; ++i) {
          const char* r = records + i * rb;
          const uint32_t pos = position_of[RecordId(r)];
          if (pos == kNoPosition) continue;  // constant metacell, or not in `order`
          StoreLE<uint32_t>(pos_bytes, pos);
          WritableFile* f = files[pos / per_bucket].get();
          VOXSTORE_RETURN_IF_ERROR(f->Append(pos_bytes, sizeof pos_bytes));
          VOXSTORE_RETURN_IF_ERROR(f->Append(r, rb));
        }
        return Status::Ok();
      },
      MetacellEncodeOptions{.threads = threads}));
  for (auto& f : files) VOXSTORE_RETURN_IF_ERROR(f->Close());
  files.clear();
  std::vector<uint32_t>().swap(position_of);

  std::vector<char> bucket, placed;
  for (uint64_t b = 0; b < buckets; ++b) {
    const uint64_t first = b * per_bucket;
    const uint64_t n = std::min<uint64_t>(per_bucket, order.size() - first);
    VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewReadableFile(bucket_path(b)));
    if (file->Size() != n * (rb + kBucketPositionBytes)) {
      return Status::Corruption(bucket_path(b) + ": holds " + std::to_string(file->Size()) + " bytes, expected " +
                                std::to_string(n * (rb + kBucketPositionBytes)));
    }
    bucket.resize(file->Size());
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, file->ReadAt(0, bucket.data(), bucket.size()));
    if (got != bucket.size()) return Status::IOError(bucket_path(b) + ": short read");
    placed.resize(n * rb);
    for (size_t off = 0; off < bucket.size(); off += rb + kBucketPositionBytes) {
      const uint64_t pos = LoadLE<uint32_t>(bucket.data() + off);
      std::memcpy(placed.data() + (pos - first) * rb, bucket.data() + off + kBucketPositionBytes, rb);
    }
    file.reset();
    VOXSTORE_RETURN_IF_ERROR(fs->RemoveFile(bucket_path(b)));
    VOXSTORE_RETURN_IF_ERROR(sink(first, placed.data(), n));
  }
  return Status::Ok();
}

BrickFileOptions StepBrickFileOptions(const IngestOptions& options, size_t record_bytes) {
  BrickFileOptions brick_options;
  // Small chunks keep a query's over-read low (a brick prefix costs at least one chunk); compressed
  // chunks are larger so zstd has context.
  const size_t chunk_bytes = options.compression == Compression::kNone ? kUncompressedChunkBytes : kCompressedChunkBytes;
  brick_options.records_per_chunk = static_cast<uint32_t>(std::max<size_t>(1, chunk_bytes / record_bytes));
  brick_options.compression = options.compression;
  brick_options.zstd_level = options.zstd_level;
  return brick_options;
}

Result<TimeStepEntry> FinishStepFiles(FileSystem* fs, const StepWriter& step, const CompactIntervalTree& tree,
                                      uint64_t standard_index_bytes, const BrickFileSummary& bricks,
                                      const MetacellGrid& grid, ScalarType type, const IngestRecords& pass,
                                      const StepHistogram& histogram, const IngestOptions& options) {
  const std::string index_bytes = tree.Serialize();
  VOXSTORE_ASSIGN_OR_RETURN(std::string gradient_bytes, EncodeGradientRanges(pass.gradient_ranges));
  VOXSTORE_RETURN_IF_ERROR(
      WriteBlobFile(fs, JoinPath(step.path, kGradientRangesFileName), kGradientRangesBlobKind, gradient_bytes));
  VOXSTORE_RETURN_IF_ERROR(WriteBlobFile(fs, JoinPath(step.path, kHistogramFileName), kHistogramBlobKind,
                                         EncodeStepHistogram(histogram)));
  VOXSTORE_RETURN_IF_ERROR(WriteBlobFile(fs, JoinPath(step.path, kIndexFileName), kIndexBlobKind, index_bytes));
  VOXSTORE_ASSIGN_OR_RETURN(MetacellMapSummary map, MetacellMap::Write(fs, JoinPath(step.path, kMetacellMapFileName),
                                                                       grid, type, pass.ranges, tree.RecordOrder(),
                                                                       pass.sub_blocks, options.compression,
                                                                       options.zstd_level));

  const CompactIntervalTreeStats tree_stats = tree.stats();
  TimeStepEntry entry;
  entry.timestep = step.timestep;
  entry.directory = step.directory;
  entry.stats.metacells = tree_stats.records;
  entry.stats.distinct_intervals = tree_stats.distinct_intervals;
  entry.stats.distinct_endpoints = tree_stats.distinct_endpoints;
  entry.stats.index_bytes = index_bytes.size();
  entry.stats.standard_index_bytes = standard_index_bytes;
  entry.stats.data_bytes = bricks.file_bytes;
  entry.stats.raw_bytes = bricks.raw_bytes;
  entry.stats.record_bytes = grid.RecordBytes(type);
  entry.stats.extra["tree_nodes"] = static_cast<double>(tree_stats.nodes);
  entry.stats.extra["bricks"] = static_cast<double>(tree_stats.entries);
  entry.stats.extra["chunks"] = static_cast<double>(bricks.chunks);
  entry.stats.extra["map_bono_bytes"] = static_cast<double>(map.bono_bytes);
  entry.stats.extra["map_location_bytes"] = static_cast<double>(map.location_bytes);
  entry.stats.extra["map_bytes"] = static_cast<double>(map.file_bytes);
  return entry;
}

Status ValidateIngestInput(const VolumeInfo& info, int64_t timestep, const IngestOptions& options) {
  VOXSTORE_RETURN_IF_ERROR(MetacellGrid::Validate(info.dims, options.metacell_size));
  if (timestep < 0 || timestep > kMaxTimestep) {
    return Status::InvalidArgument("timestep " + std::to_string(timestep) + ": expected 0.." +
                                   std::to_string(kMaxTimestep));
  }
  return Status::Ok();
}

Result<IngestResult> IngestTimeStep(FileSystem* fs, const std::string& store_dir, int64_t timestep,
                                    VolumeSource* source, const IngestOptions& options, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (progress == nullptr) progress = NoProgress();
  const VolumeInfo& info = source->info();
  VOXSTORE_RETURN_IF_ERROR(ValidateIngestInput(info, timestep, options));
  StoreDescription description{info, options.metacell_size, 1, options.compression};
  VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Catalog::Create(fs, store_dir, description));
  VOXSTORE_ASSIGN_OR_RETURN(StepWriter step, catalog.BeginStep(timestep));

  const MetacellGrid grid(info.dims, options.metacell_size);
  const ScalarType type = info.type;
  const size_t rb = grid.RecordBytes(type);
  const uint64_t fixed = IngestFixedMemoryBytes(info, options.metacell_size) + source->MemoryBytes();
  if (options.memory_budget < fixed + kMinIngestRecordBytes) {
    return Status::InvalidArgument("memory budget " + std::to_string(options.memory_budget >> 20) +
                                   " MiB: a " + DimsToString(info.dims) + " volume needs at least " +
                                   std::to_string((fixed + kMinIngestRecordBytes + (1 << 20) - 1) >> 20) + " MiB");
  }
  const uint64_t record_budget = options.memory_budget - fixed;

  IngestResult result;
  result.input_bytes = static_cast<uint64_t>(info.TotalBytes());
  IngestRecords pass;
  VOXSTORE_RETURN_IF_ERROR(ReadStoredMetacells(source, grid, type, record_budget, options.threads, progress, &pass));
  result.external = !pass.records_fit;

  const auto standard = ModelStandardIntervalTree(pass.intervals, type);
  const BrickFileOptions brick_options = StepBrickFileOptions(options, rb);
  const CompactIntervalTree tree =
      CompactIntervalTree::Build(std::move(pass.intervals), type, brick_options.records_per_chunk);

  const std::string bricks_path = JoinPath(step.path, kBricksFileName);
  VOXSTORE_ASSIGN_OR_RETURN(auto writer,
                            BrickFileWriter::Create(fs, bricks_path, static_cast<uint32_t>(rb), brick_options));
  StepHistogramBuilder histogram = StartStepHistogram(grid, type, pass, options.threads);
  const PositionedRecordSink append = [&](uint64_t, const char* records, uint64_t n) {
    VOXSTORE_RETURN_IF_ERROR(histogram.AddRecords(records, n));
    return writer->Append(records, n);
  };
  if (result.external) {
    VOXSTORE_RETURN_IF_ERROR(WriteExternally(fs, source, grid, type, tree.RecordOrder(), record_budget, step.path,
                                             options.threads, progress, append, &result.buckets));
  } else {
    VOXSTORE_RETURN_IF_ERROR(
        WriteInRecordOrder(pass.records, static_cast<uint64_t>(grid.total()), tree.RecordOrder(), rb, append));
    std::vector<char>().swap(pass.records);
  }
  VOXSTORE_ASSIGN_OR_RETURN(BrickFileSummary bricks, writer->Finish());
  VOXSTORE_ASSIGN_OR_RETURN(TimeStepEntry entry,
                            FinishStepFiles(fs, step, tree, standard.bytes, bricks, grid, type, pass,
                                                            histogram.histogram(), options));
  VOXSTORE_RETURN_IF_ERROR(catalog.PublishStep(entry, &step));

  result.entry = entry;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace voxstore::index
