#include "index/step/record_chunk_cache.h"

namespace voxstore::index {

RecordChunkCache::Chunk RecordChunkCache::Find(size_t part, uint64_t chunk) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = map_.find({part, chunk});
  if (it == map_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->second;
}

void RecordChunkCache::Insert(size_t part, uint64_t chunk, Chunk records) {
  if (records->size() > budget_) return;
  std::lock_guard<std::mutex> lock(mu_);
  if (map_.count({part, chunk})) return;
  bytes_ += records->size();
  lru_.emplace_front(Key{part, chunk}, std::move(records));
  map_[{part, chunk}] = lru_.begin();
  while (bytes_ > budget_) {
    bytes_ -= lru_.back().second->size();
    map_.erase(lru_.back().first);
    lru_.pop_back();
  }
}

}  // namespace voxstore::index
