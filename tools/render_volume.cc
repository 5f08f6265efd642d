#include "tools/render_volume.h"

#include "index/step/partitioned_reader.h"
#include "storage/blocks/block_format.h"
#include "storage/store/catalog.h"
#include "tools/format.h"

namespace voxstore::tools {

Result<StoreStep> OpenStoreStep(FileSystem* fs, const std::string& store, int64_t timestep) {
  // Every partition of a partitioned store holds the block files of the whole volume: use the first.
  VOXSTORE_ASSIGN_OR_RETURN(index::PartitionedStore partitioned, index::OpenPartitionedStore(fs, store));
  VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, index::OpenPartitionCatalog(fs, partitioned, 0));
  VOXSTORE_RETURN_IF_ERROR(index::CheckPartitionStep(partitioned, 0, catalog, timestep));
  StoreStep step;
  step.store = store;
  step.timestep = timestep;
  step.info = catalog.description().volume;
  step.dir = catalog.StepPath(*catalog.Find(timestep));
  return step;
}

Result<std::unique_ptr<render::PagedVolume>> OpenStepVolume(FileSystem* fs, const StoreStep& step, int b,
                                                            size_t cache_budget_bytes) {
  const std::string block_file = JoinPath(step.dir, BlockFileName(b));
  if (!fs->FileExists(block_file)) {
    return Status::NotFound("time step " + std::to_string(step.timestep) + " of store " + step.store +
                            ": no block file " + block_file + " (blocks of " + std::to_string(b) + "^3)");
  }
  return render::OpenPagedVolume(fs, step.dir, b, cache_budget_bytes);
}

Status CheckIsoValue(double iso, ScalarType type) {
  if (iso >= ScalarTypeLowest(type) && iso <= ScalarTypeMax(type)) return Status::Ok();
  return Status::InvalidArgument("--iso " + FormatFixed(iso, 3) + ": outside the " + std::string(ScalarTypeName(type)) +
                                 " range [" + FormatFixed(ScalarTypeLowest(type), 0) + ", " +
                                 FormatFixed(ScalarTypeMax(type), 0) + "]");
}

}  // namespace voxstore::tools
