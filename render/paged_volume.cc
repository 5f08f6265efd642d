#include "render/paged_volume.h"

#include <vector>

namespace voxstore::render {
namespace {

index::BonoTree BuildBono(const BlockSource& source) {
  std::vector<index::ValueRange> ranges(static_cast<size_t>(source.grid().total()));
  for (uint32_t id = 0; id < ranges.size(); ++id) ranges[id] = source.range(id);
  return index::BonoTree::Build(source.grid().counts(), ranges);
}

}  // namespace

PagedVolume::PagedVolume(std::unique_ptr<BlockSource> source, size_t cache_budget_bytes)
    : source_(std::move(source)), bono_(BuildBono(*source_)), cache_(source_.get(), cache_budget_bytes) {}

}  // namespace voxstore::render
