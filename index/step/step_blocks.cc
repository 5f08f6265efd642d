#include "index/step/step_blocks.h"

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "index/compact_interval_tree.h"
#include "index/spatial/spatial_index_file.h"
#include "index/step/time_step_ingest.h"
#include "index/step/time_step_reader.h"
#include "storage/blocks/block_file_reader.h"
#include "storage/blocks/block_file_writer.h"
#include "storage/blocks/block_format.h"
#include "storage/store/writer_directory.h"

namespace voxstore::index {
namespace {

constexpr int kBlockSizes[] = {4, 8};
constexpr char kScratchDirectory[] = "new-blocks.tmp";

// Reports a pass that counts slices (the block writers) in bytes, like the metacell passes.
class SliceBytesProgress final : public Progress {
 public:
  SliceBytesProgress(Progress* base, uint64_t slice_bytes) : base_(base), slice_bytes_(slice_bytes) {}
  void Start(uint64_t slices) override { base_->Start(slices * slice_bytes_); }
  void Advance(uint64_t slices) override { base_->Advance(slices * slice_bytes_); }
  bool Cancelled() const override { return base_->Cancelled(); }

 private:
  Progress* base_;
  uint64_t slice_bytes_;
};

// The names of a step's block and spatial index files, spatial index first.
std::vector<std::string> StepBlockFileNames() {
  std::vector<std::string> names;
  for (int b : kBlockSizes) {
    names.push_back(SpatialIndexFileName(b));
    names.push_back(BlockFileName(b));
  }
  return names;
}

// The step already has every file and its catalog entry their sizes.
bool HasStepBlockFiles(FileSystem* fs, const std::string& dir, const TimeStepEntry& entry) {
  for (const std::string& name : StepBlockFileNames()) {
    if (!fs->FileExists(JoinPath(dir, name))) return false;
  }
  return entry.stats.extra.count("block_file_bytes") > 0;
}

// Checks that `source` holds the metacells of the step: the tree its intervals build serializes to
// the bytes of the step's tree.
Status CheckStepSource(VolumeSource* source, const TimeStep& step, const std::string& what, int threads,
                       Progress* progress) {
  IngestRecords pass;  // a record budget of 0 keeps the intervals only
  VOXSTORE_RETURN_IF_ERROR(ReadStoredMetacells(source, step.grid, step.type, 0, threads, progress, &pass));
  const uint64_t metacells = pass.intervals.size();
  const CompactIntervalTree tree =
      CompactIntervalTree::Build(std::move(pass.intervals), step.type, step.tree.records_per_chunk());
  if (metacells != step.tree.record_count() || tree.Serialize() != step.tree.Serialize()) {
    return Status::InvalidArgument(
        "input " + source->Describe() + ": its metacells differ from " + what + " (" +
        std::to_string(metacells) + " non-constant metacells, the step has " +
        std::to_string(step.tree.record_count()) + "); --blocks needs the volume the step was ingested from");
  }
  return Status::Ok();
}

// Claims the step's scratch directory for this process, under the store's writer lock: one left
// by a killed run (no live owner) is removed first; one that a live run owns is refused.
Result<WriterDirectory> ClaimScratch(FileSystem* fs, const Catalog& catalog, const std::string& scratch,
                                     const std::string& what) {
  VOXSTORE_ASSIGN_OR_RETURN(StoreLock lock, catalog.LockStore());
  if (fs->IsDirectory(scratch)) {
    VOXSTORE_ASSIGN_OR_RETURN(bool abandoned, WriterDirectory::IsAbandoned(fs, scratch));
    if (!abandoned) return Status::InvalidArgument(what + ": another process is adding its block files");
    VOXSTORE_RETURN_IF_ERROR(RemoveTree(fs, scratch));
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::optional<WriterDirectory> owned, WriterDirectory::CreateNew(fs, scratch));
  if (!owned) return Status::IOError(scratch + ": created by another writer while the store was locked");
  return std::move(*owned);
}

// Writes the files into the claimed scratch directory inside the step's and renames them into place.
Result<StepBlockFiles> PlaceStepBlockFiles(FileSystem* fs, const std::string& dir, const WriterDirectory& scratch,
                                           VolumeSource* source, Progress* progress) {
  VOXSTORE_ASSIGN_OR_RETURN(StepBlockFiles files, WriteStepBlockFiles(fs, scratch.path(), source, progress));
  for (const std::string& name : StepBlockFileNames()) {
    VOXSTORE_RETURN_IF_ERROR(fs->RenameFile(JoinPath(scratch.path(), name), JoinPath(dir, name)));
  }
  VOXSTORE_RETURN_IF_ERROR(fs->SyncDir(dir));
  return files;
}

}  // namespace

Result<StepBlockFiles> WriteStepBlockFiles(FileSystem* fs, const std::string& dir, VolumeSource* source,
                                           Progress* progress) {
  StepBlockFiles files;
  SliceBytesProgress block_progress(progress, static_cast<uint64_t>(source->info().SliceBytes()));
  for (int b : kBlockSizes) {
    const std::string block_file = JoinPath(dir, BlockFileName(b));
    VOXSTORE_ASSIGN_OR_RETURN(BlockFileSummary blocks,
                              BlockFileWriter::Write(fs, block_file, source, b, &block_progress));
    files.block_file_bytes += blocks.file_bytes;
    VOXSTORE_ASSIGN_OR_RETURN(auto reader, BlockFileReader::Open(fs, block_file));
    VOXSTORE_ASSIGN_OR_RETURN(SpatialIndexSummary spatial,
                              WriteSpatialIndexFile(fs, JoinPath(dir, SpatialIndexFileName(b)), *reader));
    files.spatial["bono_bytes_" + std::to_string(b)] = static_cast<double>(spatial.bono_bytes);
    files.spatial["octree_bytes_" + std::to_string(b)] = static_cast<double>(spatial.octree_bytes);
  }
  return files;
}

void RecordStepBlockFiles(const StepBlockFiles& files, TimeStepStats* stats) {
  stats->extra["block_file_bytes"] = static_cast<double>(files.block_file_bytes);
  for (const auto& [name, bytes] : files.spatial) stats->extra[name] = bytes;
}

Result<AddBlocksResult> AddStepBlocks(FileSystem* fs, const std::string& store_dir, int64_t timestep,
                                      VolumeSource* source, int threads, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  if (progress == nullptr) progress = NoProgress();
  VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Catalog::Open(fs, store_dir));
  const StoreDescription& stored = catalog.description();
  if (stored.partitions > 1) {
    return Status::InvalidArgument("store " + store_dir + " is split into " +
                                   std::to_string(stored.partitions) +
                                   " partitions: --blocks adds block files to a step of a plain store");
  }
  VOXSTORE_ASSIGN_OR_RETURN(TimeStep step, OpenTimeStep(fs, catalog, timestep));
  // The same comparison (and message) as an ingest into this store.
  VOXSTORE_RETURN_IF_ERROR(
      Catalog::Create(fs, store_dir, {source->info(), stored.metacell_size, 1, stored.compression}).status());

  AddBlocksResult result;
  result.entry = step.entry;
  const std::string dir = catalog.StepPath(step.entry);
  if (!HasStepBlockFiles(fs, dir, step.entry)) {
    const std::string what = "time step " + std::to_string(timestep) + " of store " + store_dir;
    VOXSTORE_RETURN_IF_ERROR(CheckStepSource(source, step, what, threads, progress));
    Result<StepBlockFiles> files = Status::Cancelled("");
    {  // the scratch directory (and what a failure left in it) is removed when `scratch` goes
      VOXSTORE_ASSIGN_OR_RETURN(WriterDirectory scratch,
                                ClaimScratch(fs, catalog, JoinPath(dir, kScratchDirectory), what));
      files = PlaceStepBlockFiles(fs, dir, scratch, source, progress);
    }
    VOXSTORE_RETURN_IF_ERROR(files.status());
    RecordStepBlockFiles(*files, &result.entry.stats);
    VOXSTORE_RETURN_IF_ERROR(catalog.PublishStep(result.entry));
    result.added = true;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace voxstore::index
