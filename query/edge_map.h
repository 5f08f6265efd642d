// EdgeMap<V>: a hash map from global edge id (query/metacell_triangulator.h) to a small value,
// for the shared-vertex lookups of marching cubes, which run once per vertex on a metacell face.
//
// Open addressing with linear probing in one flat array (no allocation per entry, unlike
// std::unordered_map), capacity a power of two kept at most half full, erase by backward shift
// (no tombstones), so lookups stay short however many entries come and go. Edge ids are below
// 3 · 2^63; the all-ones key marks an empty slot and is not a valid key.
// Pointers returned by Find() / Insert() stay valid until the next Insert(), Erase() or Clear().
// Thread safety: none; one thread uses a map at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace voxstore::query {

template <typename V>
class EdgeMap {
 public:
  EdgeMap() { Rehash(kMinCapacity); }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  // The value of `edge`, or null.
  V* Find(uint64_t edge) {
    for (size_t i = Home(edge);; i = Next(i)) {
      if (slots_[i].key == edge) return &slots_[i].value;
      if (slots_[i].key == kEmpty) return nullptr;
    }
  }
  // Hints that `edge` will be looked up soon (starts loading its slot into the cache).
  void Prefetch(uint64_t edge) const { __builtin_prefetch(slots_.data() + Home(edge)); }
  // Inserts (edge, value) unless `edge` is present; returns its value and whether it was inserted.
  std::pair<V*, bool> Insert(uint64_t edge, const V& value) {
    if (2 * (size_ + 1) > slots_.size()) Rehash(2 * slots_.size());
    size_t i = Home(edge);
    for (; slots_[i].key != kEmpty; i = Next(i)) {
      if (slots_[i].key == edge) return {&slots_[i].value, false};
    }
    slots_[i] = {edge, value};
    ++size_;
    return {&slots_[i].value, true};
  }
  // Removes `edge` if present.
  void Erase(uint64_t edge) {
    size_t hole = Home(edge);
    for (; slots_[hole].key != edge; hole = Next(hole)) {
      if (slots_[hole].key == kEmpty) return;
    }
    // Backward shift: move later entries of the probe run into the hole when their home allows.
    for (size_t i = Next(hole);; i = Next(i)) {
      if (slots_[i].key == kEmpty) break;
      const size_t home = Home(slots_[i].key);
      // The entry at i may move to `hole` when its home does not lie in the cyclic range (hole, i].
      const bool stays = hole <= i ? (hole < home && home <= i) : (hole < home || home <= i);
      if (!stays) {
        slots_[hole] = slots_[i];
        hole = i;
      }
    }
    slots_[hole].key = kEmpty;
    --size_;
  }
  // Removes every entry; keeps the capacity.
  void Clear() {
    if (size_ == 0) return;
    for (Slot& s : slots_) s.key = kEmpty;
    size_ = 0;
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  static constexpr size_t kMinCapacity = 64;
  struct Slot {
    uint64_t key;
    V value;
  };

  size_t Home(uint64_t edge) const { return static_cast<size_t>((edge * 0x9E3779B97F4A7C15ull) >> shift_); }
  size_t Next(size_t i) const { return (i + 1) & (slots_.size() - 1); }

  void Rehash(size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{kEmpty, V{}});
    shift_ = 64;
    for (size_t c = capacity; c > 1; c /= 2) --shift_;
    size_ = 0;
    for (const Slot& s : old) {
      if (s.key != kEmpty) Insert(s.key, s.value);
    }
  }

  std::vector<Slot> slots_;
  size_t size_ = 0;
  int shift_ = 64;
};

}  // namespace voxstore::query
