// How a frame spends the Renderer's memory budget (RendererOptions::memory_budget, voxstore/render.h)
// in blocks alive at once: each thread's BlockMemo pins its slots' blocks, each thread holds a few
// blocks in use while it loads one (a gradient block reads its value block and six face
// neighbours), and the caches keep the rest (BlockCache: resident blocks and prefetch batches).
// The memos take at most half of the budget (a power of two of slots each, at most
// 2^kMaxMemoSlotBits); the caches share what the memos and the blocks in use leave, evenly.
// A budget below the working minimum (one slot and the blocks in use per thread) keeps only that.
#pragma once

#include <algorithm>
#include <cstddef>

#include "render/block_memo.h"

namespace voxstore::render {

struct RenderMemoryPlan {
  int memo_slot_bits = kMaxMemoSlotBits;  // each thread's BlockMemo
  size_t cache_bytes = 0;                 // each open cache's budget
};

// Blocks one thread holds in use besides its memo: the block being loaded, and for a gradient
// block the value block and its six face neighbours.
inline constexpr size_t kBlocksInUsePerThread = 8;

// `slot_bytes`: what one memo slot pins (its block and its payload's); `block_bytes`: the largest
// block of the open caches; `caches` >= 1.
inline RenderMemoryPlan PlanRenderMemory(size_t budget, int threads, size_t slot_bytes, size_t block_bytes,
                                         size_t caches) {
  const size_t t = static_cast<size_t>(std::max(threads, 1));
  RenderMemoryPlan plan;
  while (plan.memo_slot_bits > 0 && t * (slot_bytes << plan.memo_slot_bits) > budget / 2) --plan.memo_slot_bits;
  const size_t fixed = t * ((slot_bytes << plan.memo_slot_bits) + kBlocksInUsePerThread * block_bytes);
  plan.cache_bytes = (budget - std::min(budget, fixed)) / caches;
  return plan;
}

}  // namespace voxstore::render
