// PagedVolume: what the ray casters render — a BlockSource, the BONO tree over its blocks and a
// BlockCache paging the blocks in (STYLE.md, practice 7). Built once per volume; the BONO tree is
// built from the sources' per-block (min, max), without reading any block.
// Owns the source and the cache. Thread safety: const methods and cache() are safe to use from
// many threads.
#pragma once

#include <cstddef>
#include <memory>

#include "index/spatial/bono_tree.h"
#include "render/block_cache.h"
#include "render/block_source.h"

namespace voxstore::render {

class PagedVolume {
 public:
  PagedVolume(std::unique_ptr<BlockSource> source, size_t cache_budget_bytes);

  const BlockSource& source() const { return *source_; }
  const BlockGrid& grid() const { return source_->grid(); }
  const index::BonoTree& bono() const { return bono_; }
  BlockCache& cache() { return cache_; }

 private:
  std::unique_ptr<BlockSource> source_;
  index::BonoTree bono_;
  BlockCache cache_;
};

}  // namespace voxstore::render
