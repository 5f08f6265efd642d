// RecordChunkCache: decoded brick chunks kept for the look-ups of single records (a renderer's
// blocks, a box read back). A chunk is what a brick file reads and checksums at a time and holds
// tens of records unrelated in space, so without a cache a frame that needs k records of one chunk
// reads it k times. Least recently used chunks go first, within a byte budget.
// Thread safety: every method may be called concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

namespace voxstore::index {

class RecordChunkCache {
 public:
  // The records of one chunk, decompressed.
  using Chunk = std::shared_ptr<const std::vector<char>>;

  explicit RecordChunkCache(size_t budget_bytes) : budget_(budget_bytes) {}

  // Chunk `chunk` of partition `part`'s brick file, or nullptr.
  Chunk Find(size_t part, uint64_t chunk);
  // Keeps `records` as that chunk (nothing when the budget cannot hold it).
  void Insert(size_t part, uint64_t chunk, Chunk records);

 private:
  using Key = std::pair<size_t, uint64_t>;
  struct KeyHash {
    size_t operator()(const Key& k) const { return std::hash<uint64_t>()(k.second * 1000003u + k.first); }
  };
  using Entry = std::pair<Key, Chunk>;

  const size_t budget_;
  std::mutex mu_;
  size_t bytes_ = 0;
  std::list<Entry> lru_;  // front: most recently used
  std::unordered_map<Key, std::list<Entry>::iterator, KeyHash> map_;
};

}  // namespace voxstore::index
