// RenderIsosurface: isosurface ray casting of a PagedVolume (dissertation ch. 5) — the hybrid
// caster (k >= 1) and the octree ray caster baseline (k = 0). Both share the per-ray work of
// IsoTracer and produce the same image.
//
// Hybrid: Phase I builds per 2 × 2 pixel group a list of at most k blocks (GenerateBlockLists);
// the listed blocks are prefetched into the cache in Phase II order; Phase II casts a ray only
// where the group's list is non-empty, walking the listed blocks through their octrees, and
// resumes with a BONO traversal (skipping the listed blocks) when a full list gave no hit.
// Phase II tiles are Z-ordered, grouped by weight and handed out dynamically (tile_schedule.h).
// Baseline: every pixel's ray traverses the BONO tree; 8 × 8 tiles handed out dynamically.
// Statistics are a plain struct returned with the image. Thread safety: one render per volume at a
// time is not required — renders only share the (thread-safe) cache.
#pragma once

#include <cstdint>

#include "render/block_memo.h"
#include "render/camera.h"
#include "render/frame_stats.h"
#include "render/image.h"
#include "render/paged_volume.h"
#include "voxstore/progress.h"

namespace voxstore::render {

struct IsoRenderOptions {
  double iso = 0;        // λ: the surface where the trilinear field crosses it
  int k = 22;            // list bound per 2 × 2 group (§5.6.2); 0 = octree ray caster baseline
  int threads = 0;       // 0 = all hardware threads
  bool prefetch = true;  // page the listed blocks in ahead of Phase II
  Progress* progress = nullptr;  // told the tiles; may cancel the frame (frame_driver.h)
  int memo_slot_bits = kMaxMemoSlotBits;  // each thread's BlockMemo: 2^bits slots (render_budget.h)
};

struct RenderThreadWork : FrameThreadWork {
  int64_t intersections = 0;
};

// rays_without_hit: cast rays that found no surface.
struct IsoRenderStats : FrameStats<RenderThreadWork> {
  int64_t intersections = 0;  // exact ray–cell intersections
};

struct IsoRenderResult {
  Image image;
  IsoRenderStats stats;
};

Result<IsoRenderResult> RenderIsosurface(PagedVolume* volume, const Camera& camera, const IsoRenderOptions& options);

// §5.3.2's adaptive block size: 4 when an 8-block at the volume centre would cover more than
// 12 pixels across (close views), else 8.
int ChooseBlockSize(const Camera& camera, const Dims& dims);

}  // namespace voxstore::render
