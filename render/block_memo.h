// BlockMemo: one thread's memo of the blocks it used last, in front of a BlockCache — a
// direct-mapped table (by a Fibonacci hash of the block id, so that the ids of a block row or
// column, strides of nx and nx·ny, spread over the slots) of the cache's shared pointers. A ray
// caster visits the same blocks for neighbouring rays; with the memo those visits skip the
// cache's lock, which otherwise serialises the threads.
//
// Each slot carries a `Payload` that the caller derives from the block when it enters the memo
// (the DVR caster: the gradient block and the visible-leaf mask); Get() fills it on a miss.
// The memo keeps up to slots() blocks alive (BlockCache::Get's shared pointers, plus what the
// payloads hold), so its slots are part of the memory budget: the Renderer sizes them with
// PlanRenderMemory (render_budget.h), at most 2^kMaxMemoSlotBits. 16,384 slots, not 4,096, because a far
// view of a large volume visits a few thousand blocks per tile along its rays: rmi 512×512×480 at
// 512² made 1.42 M memo misses per DVR frame with 4,096 slots, 0.57 M with 16,384, and ran 1.4×
// faster (bench/RESULTS.md, "render (dvr)"). Not thread-safe: one memo per thread; it must not
// outlive the cache's blocks' users.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "render/block_cache.h"
#include "voxstore/status.h"

namespace voxstore::render {

inline constexpr int kMaxMemoSlotBits = 14;

template <typename Payload>
class BlockMemo {
 public:

  struct Slot {
    uint32_t id = std::numeric_limits<uint32_t>::max();  // max: empty
    std::shared_ptr<const CachedBlock> block;
    Payload payload{};
  };

  // 2^slot_bits slots, slot_bits in [0, kMaxMemoSlotBits].
  explicit BlockMemo(int slot_bits = kMaxMemoSlotBits) : slots_(size_t{1} << slot_bits), shift_(32 - slot_bits) {}

  size_t slots() const { return slots_.size(); }

  // Block `id` and its payload; on a miss reads the block through `cache` and then calls
  // `Status fill(const CachedBlock& block, Payload* payload)`. Errors leave the slot empty.
  template <typename Fill>
  Result<const Slot*> Get(BlockCache& cache, uint32_t id, Fill&& fill) {
    Slot& slot = slots_[SlotIndex(id)];
    if (slot.id == id) return &slot;
    slot.id = std::numeric_limits<uint32_t>::max();
    VOXSTORE_ASSIGN_OR_RETURN(slot.block, cache.Get(id));
    slot.payload = Payload{};
    VOXSTORE_RETURN_IF_ERROR(fill(*slot.block, &slot.payload));
    slot.id = id;
    return &slot;
  }
  // Block `id`'s slot when the memo holds it, else nullptr; reads nothing.
  const Slot* Find(uint32_t id) const {
    const Slot& slot = slots_[SlotIndex(id)];
    return slot.id == id ? &slot : nullptr;
  }

 private:
  // A 64-bit shift, so that one slot (shift_ 32) takes every id.
  size_t SlotIndex(uint32_t id) const { return uint64_t{id * uint32_t{2654435769u}} >> shift_; }

  std::vector<Slot> slots_;
  int shift_;
};

}  // namespace voxstore::render
