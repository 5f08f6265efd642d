#include "index/step/time_step_reader.h"

#include "index/step/time_step_ingest.h"
#include "storage/store/blob_file.h"

namespace voxstore::index {

Result<TimeStep> OpenTimeStep(FileSystem* fs, const Catalog& catalog, int64_t timestep,
                              const FileOptions& brick_file_options) {
  auto entry = catalog.Find(timestep);
  if (!entry) {
    return Status::NotFound("store " + catalog.dir() + ": no time step " + std::to_string(timestep) + " (has " +
                            DescribeTimesteps(catalog.timesteps()) + ")");
  }
  const StoreDescription& d = catalog.description();
  if (d.partitions > 1) {
    // The top catalog of a partitioned store lists steps but holds no data: each partition does.
    return Status::InvalidArgument("store " + catalog.dir() + " is split into " + std::to_string(d.partitions) +
                                   " partitions: query it with voxstore query (one rank per partition), or "
                                   "open one partition's directory");
  }
  TimeStep step;
  step.entry = *entry;
  step.grid = MetacellGrid(d.volume.dims, d.metacell_size);
  step.type = d.volume.type;
  const std::string dir = catalog.StepPath(*entry);
  const std::string index_path = JoinPath(dir, kIndexFileName);
  VOXSTORE_ASSIGN_OR_RETURN(std::string bytes, ReadBlobFile(fs, index_path, kIndexBlobKind));
  VOXSTORE_ASSIGN_OR_RETURN(step.tree, CompactIntervalTree::Deserialize(bytes, step.type, index_path));
  VOXSTORE_ASSIGN_OR_RETURN(step.bricks,
                            BrickFileReader::Open(fs, JoinPath(dir, kBricksFileName), brick_file_options));
  const uint64_t expected_bytes = step.grid.RecordBytes(step.type);
  if (step.bricks->record_bytes() != expected_bytes || step.bricks->record_count() != step.tree.record_count()) {
    return Status::Corruption(step.bricks->path() + ": holds " + std::to_string(step.bricks->record_count()) +
                              " records of " + std::to_string(step.bricks->record_bytes()) + " bytes, index expects " +
                              std::to_string(step.tree.record_count()) + " of " + std::to_string(expected_bytes));
  }
  if (step.tree.records_per_chunk() != 0 && step.tree.records_per_chunk() != step.bricks->records_per_chunk()) {
    return Status::Corruption(step.bricks->path() + ": chunks of " + std::to_string(step.bricks->records_per_chunk()) +
                              " records, index " + index_path + " summarizes chunks of " +
                              std::to_string(step.tree.records_per_chunk()));
  }
  return step;
}

}  // namespace voxstore::index
