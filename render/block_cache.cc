#include "render/block_cache.h"

#include <algorithm>
#include <optional>

namespace voxstore::render {

BlockCache::BlockCache(const BlockSource* source, size_t budget_bytes, const index::SpatialIndexFile* octrees)
    : source_(source), octrees_(octrees), budget_(budget_bytes) {}

BlockCache::~BlockCache() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  prefetch_cv_.notify_all();
  if (prefetcher_.joinable()) prefetcher_.join();
}

size_t BlockCache::BlockBytes() const {
  return sizeof(CachedBlock) + source_->grid().ValueCount() * sizeof(float);
}

Result<BlockCache::Entry> BlockCache::Load(uint32_t id) const {
  std::vector<float> values(source_->grid().ValueCount());
  VOXSTORE_RETURN_IF_ERROR(source_->ReadBlock(id, values.data()));
  return MakeEntry(id, std::move(values));
}

Result<BlockCache::Entry> BlockCache::MakeEntry(uint32_t id, std::vector<float> values) const {
  const size_t bytes = BlockBytes();
  const size_t now = live_->now.fetch_add(bytes) + bytes;
  for (size_t peak = live_->peak.load(); peak < now && !live_->peak.compare_exchange_weak(peak, now);) {
  }
  std::shared_ptr<CachedBlock> block(new CachedBlock, [live = live_, bytes](CachedBlock* b) {
    live->now.fetch_sub(bytes);
    delete b;
  });
  block->id = id;
  block->origin = source_->grid().Origin(id);
  block->cells = source_->grid().CellExtent(id);
  block->values = std::move(values);
  std::optional<index::BlockOctree> stored;
  if (octrees_ != nullptr) {
    VOXSTORE_ASSIGN_OR_RETURN(stored, octrees_->ReadOctree(id));
  }
  block->octree = stored ? *stored
                         : index::BlockOctree::Build(block->values.data(), source_->grid().b(), block->cells);
  return Entry(std::move(block));
}

BlockCache::Entry BlockCache::InsertLocked(Entry entry) {
  auto it = map_.find(entry->id);
  if (it != map_.end()) return *it->second;  // another thread loaded it meanwhile
  lru_.push_front(entry);
  map_[entry->id] = lru_.begin();
  EvictLocked(1);
  EvictLocked(0);  // a budget below one block keeps nothing
  return entry;
}

void BlockCache::EvictLocked(size_t keep) {
  while (lru_.size() > keep && (lru_.size() + prefetch_reading_) * BlockBytes() > budget_) {
    map_.erase(lru_.back()->id);
    lru_.pop_back();
    ++stats_.evictions;
  }
}

size_t BlockCache::budget_bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return budget_;
}

void BlockCache::SetBudget(size_t budget_bytes) {
  std::lock_guard<std::mutex> lock(mu_);
  budget_ = budget_bytes;
  EvictLocked(0);
}

Result<std::shared_ptr<const CachedBlock>> BlockCache::Get(uint32_t id) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = map_.find(id);
    if (it != map_.end()) {
      ++stats_.hits;
      lru_.splice(lru_.begin(), lru_, it->second);
      return *it->second;
    }
  }
  VOXSTORE_ASSIGN_OR_RETURN(Entry entry, Load(id));
  std::lock_guard<std::mutex> lock(mu_);
  ++stats_.misses;
  stats_.bytes_read += source_->StoredBlockBytes();
  return InsertLocked(std::move(entry));
}

void BlockCache::Prefetch(std::vector<uint32_t> ids) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    prefetch_ids_ = std::move(ids);
    prefetch_pos_ = 0;
    if (!prefetcher_.joinable()) prefetcher_ = std::thread([this] { PrefetchLoop(); });
  }
  prefetch_cv_.notify_all();
}

void BlockCache::WaitForPrefetch() {
  std::unique_lock<std::mutex> lock(mu_);
  prefetch_cv_.wait(lock, [this] { return stop_ || (prefetch_pos_ >= prefetch_ids_.size() && !prefetch_busy_); });
}

void BlockCache::EndPrefetch() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    prefetch_pos_ = prefetch_ids_.size();
  }
  WaitForPrefetch();
}

void BlockCache::PrefetchLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  std::vector<uint32_t> batch;
  while (true) {
    if (prefetch_pos_ >= prefetch_ids_.size()) prefetch_cv_.notify_all();  // wakes WaitForPrefetch()
    prefetch_cv_.wait(lock, [this] { return stop_ || prefetch_pos_ < prefetch_ids_.size(); });
    if (stop_) return;
    // The next blocks not yet cached, as many as the budget still takes (prefetching more would
    // evict what it loaded), read together so the source can order and coalesce its reads.
    const size_t blocks = budget_ / BlockBytes();
    const size_t room = blocks > lru_.size() ? blocks - lru_.size() : 0;
    batch.clear();
    while (prefetch_pos_ < prefetch_ids_.size() && batch.size() < std::min(room, kPrefetchBatch)) {
      const uint32_t id = prefetch_ids_[prefetch_pos_++];
      if (!map_.count(id)) batch.push_back(id);
    }
    if (room == 0) prefetch_pos_ = prefetch_ids_.size();
    if (batch.empty()) continue;
    prefetch_busy_ = true;
    prefetch_reading_ = batch.size();
    lock.unlock();
    std::vector<Entry> loaded;
    // A failed read is reported by the Get() that needs the block.
    const Status read = source_->ReadBlocks(batch, [&](uint32_t id, const float* values) -> Status {
      const size_t n = source_->grid().ValueCount();
      VOXSTORE_ASSIGN_OR_RETURN(Entry entry, MakeEntry(id, std::vector<float>(values, values + n)));
      loaded.push_back(std::move(entry));
      return Status::Ok();
    });
    (void)read;
    lock.lock();
    prefetch_busy_ = false;
    prefetch_reading_ = 0;
    for (Entry& entry : loaded) {
      ++stats_.prefetched;
      stats_.bytes_read += source_->StoredBlockBytes();
      InsertLocked(std::move(entry));
    }
  }
}

BlockCacheStats BlockCache::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

size_t BlockCache::live_bytes() const { return live_->now.load(); }

size_t BlockCache::peak_live_bytes() const { return live_->peak.load(); }

void BlockCache::ResetPeakLiveBytes() { live_->peak.store(live_->now.load()); }

size_t BlockCache::resident_bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return lru_.size() * BlockBytes();
}

}  // namespace voxstore::render
