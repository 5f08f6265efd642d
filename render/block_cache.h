// BlockCache: the renderer's blocks in memory, paged in from a BlockSource under a byte budget,
// least recently used first out; each cached block carries its min/max octree, read on load from the
// block file's stored spatial index when the cache has one, else built from the block's samples.
//
// Get() returns a shared pointer, so a block stays valid for its user even after eviction; the
// budget bounds what the cache itself keeps, its resident blocks and the prefetch batch being read
// (blocks in use, such as those a BlockMemo holds, are the caller's: render_budget.h plans both).
// live_bytes() counts every block of this cache still alive, wherever it is held.
// Prefetch() pages a list of blocks in on a background thread, in order, batches of them at a time
// (BlockSource::ReadBlocks, which may reorder a batch for its reads), until the budget is reached;
// it replaces any earlier prefetch request. The cache owns neither the source nor the
// spatial index file.
// Thread safety: all methods may be called from many threads at once.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include "index/spatial/block_octree.h"
#include "index/spatial/spatial_index_file.h"
#include "render/block_source.h"

namespace voxstore::render {

struct CachedBlock {
  uint32_t id = 0;
  std::array<int64_t, 3> origin{};  // BlockGrid::Origin(id), kept for the casters' per-node boxes
  std::array<int, 3> cells{};       // BlockGrid::CellExtent(id)
  std::vector<float> values;        // (b+1)^3 vertex samples, x fastest
  index::BlockOctree octree;
};

struct BlockCacheStats {
  int64_t hits = 0;
  int64_t misses = 0;      // Get() calls that read the block
  int64_t prefetched = 0;  // blocks read by Prefetch()
  int64_t evictions = 0;
  uint64_t bytes_read = 0;
};

class BlockCache {
 public:
  // `octrees`: the stored octrees of `source`'s blocks, or nullptr to build them on load.
  BlockCache(const BlockSource* source, size_t budget_bytes, const index::SpatialIndexFile* octrees = nullptr);
  ~BlockCache();
  BlockCache(const BlockCache&) = delete;
  BlockCache& operator=(const BlockCache&) = delete;

  Result<std::shared_ptr<const CachedBlock>> Get(uint32_t id);
  void Prefetch(std::vector<uint32_t> ids);
  // Waits until the current prefetch request is done (for tests and measurements).
  void WaitForPrefetch();
  // Drops what is left of the current prefetch request and waits for the batch being read (a
  // frame calls it when it is done: its blocks are all loaded by then).
  void EndPrefetch();

  BlockCacheStats stats() const;
  size_t resident_bytes() const;
  size_t budget_bytes() const;
  // Changes the budget; a smaller one evicts least recently used blocks down to it at once.
  void SetBudget(size_t budget_bytes);
  // Memory one cached block takes.
  size_t BlockBytes() const;
  // Bytes of this cache's blocks alive now (cached, or held by callers), and the most since
  // ResetPeakLiveBytes() (or construction).
  size_t live_bytes() const;
  size_t peak_live_bytes() const;
  void ResetPeakLiveBytes();

 private:
  using Entry = std::shared_ptr<const CachedBlock>;
  struct LiveBytes {
    std::atomic<size_t> now{0}, peak{0};
  };
  // Blocks the prefetcher reads in one ReadBlocks() call.
  static constexpr size_t kPrefetchBatch = 1024;

  Result<Entry> Load(uint32_t id) const;
  Result<Entry> MakeEntry(uint32_t id, std::vector<float> values) const;
  // REQUIRES: mu_ held. Inserts (or finds) `entry`, evicting least recently used blocks.
  Entry InsertLocked(Entry entry);
  // REQUIRES: mu_ held. Evicts least recently used blocks while more than `keep` blocks are
  // cached and they and the prefetch batch being read are over budget.
  void EvictLocked(size_t keep);
  void PrefetchLoop();

  const BlockSource* source_;
  const index::SpatialIndexFile* octrees_;
  // Shared with the blocks' deleters: a block may outlive its cache.
  const std::shared_ptr<LiveBytes> live_ = std::make_shared<LiveBytes>();
  mutable std::mutex mu_;
  size_t budget_;  // guarded by mu_
  std::list<Entry> lru_;  // front: most recently used
  std::unordered_map<uint32_t, std::list<Entry>::iterator> map_;
  BlockCacheStats stats_;

  std::condition_variable prefetch_cv_;
  std::vector<uint32_t> prefetch_ids_;
  size_t prefetch_pos_ = 0;
  bool prefetch_busy_ = false;
  size_t prefetch_reading_ = 0;  // blocks of the batch being read, counted against the budget
  bool stop_ = false;
  std::thread prefetcher_;
};

}  // namespace voxstore::render
