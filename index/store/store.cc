// The Store of the public API (voxstore/store.h): the one module that knows a store's layout. It
// composes the catalog (storage/store/catalog.h), the ingest pipelines (index/step/) and the
// partitioned reader; every call re-reads the catalog, so other writers' steps are seen.
#include <utility>

#include "index/step/partitioned_ingest.h"
#include "index/step/partitioned_reader.h"
#include "index/step/step_histogram.h"
#include "index/step/step_metacells.h"
#include "index/step/time_step_ingest.h"
#include "index/step/time_step_reader.h"
#include "index/store/store_step.h"
#include "storage/store/catalog.h"
#include "voxstore/store.h"

namespace voxstore {
namespace {

using index::PartitionedStore;

// Bytes of `path` on disk; 0 when it is missing.
uint64_t FileBytes(FileSystem* fs, const std::string& path) {
  auto size = fs->GetFileSize(path);
  return size.ok() ? *size : 0;
}

Status NoSuchStep(const PartitionedStore& store, int64_t timestep) {
  return Status::NotFound("store " + store.catalog.dir() + ": no time step " + std::to_string(timestep) + " (has " +
                          DescribeTimesteps(store.catalog.timesteps()) + ")");
}

// The entries of `store` to report: all, or only `timestep`.
Result<std::vector<TimeStepEntry>> SelectedEntries(const PartitionedStore& store, std::optional<int64_t> timestep) {
  if (!timestep) return store.catalog.entries();
  auto entry = store.catalog.Find(*timestep);
  if (!entry) return NoSuchStep(store, *timestep);
  return std::vector<TimeStepEntry>{*entry};
}

class StoreImpl final : public Store {
 public:
  StoreImpl(FileSystem* fs, std::string dir) : fs_(fs), dir_(std::move(dir)) {}

  const std::string& path() const override { return dir_; }

  Result<IngestResult> Ingest(int64_t timestep, VolumeSource* source, const IngestOptions& options,
                              Progress* progress) override {
    if (progress == nullptr) progress = NoProgress();
    if (options.partitions < 1 || (options.partitions == 1 && !options.partition_dirs.empty())) {
      return Status::InvalidArgument("partitions " + std::to_string(options.partitions) +
                                     ": expected 1 (a plain store) or, with partition directories, at least 2");
    }
    if (options.partitions == 1) return index::IngestTimeStep(fs_, dir_, timestep, source, options, progress);
    VOXSTORE_ASSIGN_OR_RETURN(
        index::PartitionedIngestResult partitioned,
        index::IngestPartitionedTimeStep(fs_, dir_, timestep, source, options,
                                         index::PartitionOptions{options.partitions, options.partition_dirs}, progress));
    IngestResult result{partitioned.entry, partitioned.input_bytes, partitioned.seconds, partitioned.external,
                        partitioned.buckets, {}};
    for (const TimeStepEntry& e : partitioned.partition_entries) result.partition_metacells.push_back(e.stats.metacells);
    return result;
  }

  Result<StoreDescription> Describe() const override {
    VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Catalog::Open(fs_, dir_));
    return catalog.description();
  }

  Result<std::vector<int64_t>> Timesteps() const override {
    if (!fs_->FileExists(JoinPath(dir_, kCatalogFileName))) return std::vector<int64_t>{};
    VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Catalog::Open(fs_, dir_));
    return catalog.timesteps();
  }

  Result<StoreInfo> Info(std::optional<int64_t> timestep) const override {
    VOXSTORE_ASSIGN_OR_RETURN(PartitionedStore store, index::OpenPartitionedStore(fs_, dir_));
    VOXSTORE_RETURN_IF_ERROR(SelectedEntries(store, timestep).status());
    StoreInfo info;
    info.description = store.catalog.description();
    info.catalog_bytes = FileBytes(fs_, JoinPath(dir_, kCatalogFileName));
    if (store.partitions() > 1) {
      info.catalog_bytes += FileBytes(fs_, JoinPath(dir_, index::kPartitionLayoutFileName));
      for (int r = 0; r < store.partitions(); ++r) {
        info.partition_paths.push_back(store.layout.PartitionPath(r));
        info.catalog_bytes += FileBytes(fs_, JoinPath(store.layout.PartitionPath(r), kCatalogFileName));
      }
    }
    info.store_bytes = info.catalog_bytes;
    for (const TimeStepEntry& e : store.catalog.entries()) {
      info.index_bytes += e.stats.index_bytes;
      VOXSTORE_ASSIGN_OR_RETURN(auto files, index::StepFileBytes(fs_, store, e.timestep));
      StepInfo step{e, std::move(files), 0, {}};
      for (const auto& [name, n] : step.file_bytes) step.bytes += n;
      info.store_bytes += step.bytes;
      if (!timestep || e.timestep == *timestep) info.steps.push_back(std::move(step));
    }
    if (store.partitions() > 1) {
      for (int r = 0; r < store.partitions(); ++r) {
        VOXSTORE_ASSIGN_OR_RETURN(Catalog part, index::OpenPartitionCatalog(fs_, store, r));
        for (StepInfo& step : info.steps) {
          VOXSTORE_RETURN_IF_ERROR(index::CheckPartitionStep(store, r, part, step.entry.timestep));
          step.partition_metacells.push_back(part.Find(step.entry.timestep)->stats.metacells);
        }
      }
    }
    return info;
  }

  Status Verify(std::optional<int64_t> timestep) const override {
    VOXSTORE_ASSIGN_OR_RETURN(PartitionedStore store, index::OpenPartitionedStore(fs_, dir_));
    VOXSTORE_ASSIGN_OR_RETURN(std::vector<TimeStepEntry> selected, SelectedEntries(store, timestep));
    for (const TimeStepEntry& e : selected) {
      for (int r = 0; r < store.partitions(); ++r) {
        VOXSTORE_ASSIGN_OR_RETURN(index::TimeStep step, index::OpenPartitionTimeStep(fs_, store, r, e.timestep));
        VOXSTORE_RETURN_IF_ERROR(step.bricks->VerifyAll());
      }
      // The metacell maps and gradient ranges: their checksums are checked on opening.
      VOXSTORE_RETURN_IF_ERROR(index::OpenStepMetacells(fs_, store, e.timestep).status());
      auto histogram = index::ReadStepHistogram(fs_, store, e.timestep);
      if (!histogram.ok() && histogram.status().code() != Status::Code::kNotFound) return histogram.status();
    }
    return Status::Ok();
  }

  Result<std::shared_ptr<const Step>> OpenStep(int64_t timestep, const OpenStepOptions& options) const override {
    VOXSTORE_ASSIGN_OR_RETURN(PartitionedStore store, index::OpenPartitionedStore(fs_, dir_));
    if (!store.catalog.Find(timestep)) return NoSuchStep(store, timestep);
    return std::shared_ptr<const Step>(std::make_shared<index::StoreStep>(fs_, std::move(store), timestep, options));
  }

 private:
  FileSystem* fs_;
  std::string dir_;
};

}  // namespace

std::string DescribeTimesteps(const std::vector<int64_t>& steps) {
  if (steps.empty()) return "none";
  if (steps.size() == 1) return std::to_string(steps.front());
  if (steps.back() - steps.front() + 1 == static_cast<int64_t>(steps.size())) {
    return std::to_string(steps.front()) + ".." + std::to_string(steps.back());
  }
  std::string out;
  for (size_t i = 0; i < steps.size() && i < 8; ++i) out += (i ? ", " : "") + std::to_string(steps[i]);
  return steps.size() > 8 ? out + ", ..." : out;
}

Result<std::unique_ptr<Store>> Store::Open(const std::string& dir, FileSystem* fs) {
  if (fs == nullptr) fs = DefaultFileSystem();
  VOXSTORE_RETURN_IF_ERROR(index::OpenPartitionedStore(fs, dir).status());
  return std::unique_ptr<Store>(std::make_unique<StoreImpl>(fs, dir));
}

Result<std::unique_ptr<Store>> Store::Create(const std::string& dir, FileSystem* fs) {
  if (fs == nullptr) fs = DefaultFileSystem();
  // Nothing is read here: another writer may be creating the store right now (a partitioned store's
  // catalog.json exists before its partitions.json); the ingest checks the store under its lock.
  if (fs->FileExists(dir) && !fs->IsDirectory(dir)) {
    return Status::InvalidArgument(dir + ": not a directory (a store is a directory)");
  }
  return std::unique_ptr<Store>(std::make_unique<StoreImpl>(fs, dir));
}

}  // namespace voxstore
