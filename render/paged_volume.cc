#include "render/paged_volume.h"

#include <vector>

#include "index/store/store_step.h"
#include "render/brick_block_source.h"
#include "storage/blocks/block_format.h"

namespace voxstore::render {
namespace {

index::BonoTree BuildBono(const BlockSource& source) {
  std::vector<index::ValueRange> ranges(static_cast<size_t>(source.grid().total()));
  for (uint32_t id = 0; id < ranges.size(); ++id) ranges[id] = source.range(id);
  return index::BonoTree::Build(source.grid().counts(), ranges);
}

}  // namespace

PagedVolume::PagedVolume(std::unique_ptr<BlockSource> source, size_t cache_budget_bytes,
                         std::unique_ptr<index::SpatialIndexFile> stored)
    : source_(std::move(source)),
      stored_(std::move(stored)),
      bono_(stored_ ? index::BonoTree() : BuildBono(*source_)),
      cache_(source_.get(), cache_budget_bytes, stored_.get()) {}

Result<std::unique_ptr<PagedVolume>> OpenPagedVolume(FileSystem* fs, const std::string& dir, int b,
                                                     size_t cache_budget_bytes) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<BlockSource> source, OpenBlockDirectory(fs, dir, b));
  std::unique_ptr<index::SpatialIndexFile> stored;
  const std::string index_path = JoinPath(dir, index::SpatialIndexFileName(b));
  if (fs->FileExists(index_path)) {
    VOXSTORE_ASSIGN_OR_RETURN(stored, index::SpatialIndexFile::Open(fs, index_path, source->grid(), source->type()));
  }
  return std::make_unique<PagedVolume>(std::move(source), cache_budget_bytes, std::move(stored));
}

Result<std::unique_ptr<PagedVolume>> OpenStepPagedVolume(const Step& opened, int b, size_t cache_budget_bytes) {
  const index::StoreStep& store_step = index::AsStoreStep(opened);
  FileSystem* fs = store_step.fs();
  VOXSTORE_ASSIGN_OR_RETURN(std::shared_ptr<const index::StepMetacells> step, store_step.Metacells());
  if (step->parts.empty()) {
    const std::string block_file = JoinPath(step->block_dir, BlockFileName(b));
    if (!fs->FileExists(block_file)) {
      return Status::NotFound("time step " + std::to_string(step->timestep) + " of store " + step->store +
                              ": no block file " + block_file + " (blocks of " + std::to_string(b) + "^3)");
    }
    return OpenPagedVolume(fs, step->block_dir, b, cache_budget_bytes);
  }
  return std::make_unique<PagedVolume>(NewBrickBlockSource(std::move(step), b), cache_budget_bytes);
}

}  // namespace voxstore::render
