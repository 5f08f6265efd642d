// PagedVolume: what the ray casters render — a BlockSource, the BONO tree over its blocks and a
// BlockCache paging the blocks in (STYLE.md, practice 7). Built once per volume. With a stored
// spatial index file (index/spatial/spatial_index_file.h, written at ingest) the BONO tree and the
// blocks' octrees are read from it; without one (older stores, volumes from BlockSources such as
// the gradient magnitudes) the BONO tree is built from the source's per-block (min, max), without
// reading any block, and each octree when its block is paged in.
// Owns the source, the spatial index file and the cache. Thread safety: const methods and cache()
// are safe to use from many threads.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "index/spatial/bono_tree.h"
#include "index/spatial/spatial_index_file.h"
#include "render/block_cache.h"
#include "render/block_source.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/store.h"

namespace voxstore::render {

class PagedVolume {
 public:
  // `stored`: the spatial index file of `source`'s blocks, or nullptr to build the indexes.
  PagedVolume(std::unique_ptr<BlockSource> source, size_t cache_budget_bytes,
              std::unique_ptr<index::SpatialIndexFile> stored = nullptr);

  const BlockSource& source() const { return *source_; }
  const BlockGrid& grid() const { return source_->grid(); }
  const index::BonoTree& bono() const { return stored_ ? stored_->bono() : bono_; }
  // The stored spatial index file, or nullptr when the indexes were built.
  const index::SpatialIndexFile* stored_index() const { return stored_.get(); }
  BlockCache& cache() { return cache_; }

 private:
  std::unique_ptr<BlockSource> source_;
  std::unique_ptr<index::SpatialIndexFile> stored_;
  index::BonoTree bono_;  // built when there is no stored index
  BlockCache cache_;
};

// Opens the blocks of size b in `dir` (OpenBlockDirectory) with the spatial index file beside them
// when there is one (index::SpatialIndexFileName(b)); a corrupt index file is an error naming it.
Result<std::unique_ptr<PagedVolume>> OpenPagedVolume(FileSystem* fs, const std::string& dir, int b,
                                                     size_t cache_budget_bytes);

// Opens a time step's blocks of size b: paged from its bricks (render/brick_block_source.h), or,
// for a step written by an earlier version, from its block files ("...: no block file ..." when
// that step lacks the size).
Result<std::unique_ptr<PagedVolume>> OpenStepPagedVolume(const Step& step, int b, size_t cache_budget_bytes);

}  // namespace voxstore::render
