// RenderVolumeDvr: direct volume rendering of a PagedVolume with a 1D or 2D transfer function
// (dissertation ch. 6) — the hybrid caster (k >= 1) and the k = 0 baseline (plain ray marching
// with empty-space leaping through the BONO tree and the block octrees). With pre-integration and
// shading off the model is exact (DESIGN.md, "DVR sampling"), so every k, block size and thread
// count gives the same image (up to float rounding).
//
// Hybrid: block discrimination (§6.1.2) classifies BONO nodes; Phase I lists per 2 × 2 pixel group
// the first k non-transparent blocks front to back (GenerateBlockLists); Phase II composites each
// pixel's ray through its list, then — when the list was full and the ray is not yet opaque —
// continues with a BONO traversal that skips the listed blocks (§6.1.3). Tiles weigh the sum of
// their list sizes (§6.1.4), are Z-ordered, grouped by weight and handed out dynamically. The
// baseline casts every pixel's ray through the BONO tree over 8 × 8 tiles handed out dynamically.
// The Z channel holds the distance to the first sample with α > 0 (+inf where none).
// Statistics are a plain struct returned with the image. Renders share only the thread-safe caches.
#pragma once

#include <cstdint>

#include "render/block_memo.h"
#include "render/camera.h"
#include "render/frame_stats.h"
#include "render/image.h"
#include "render/paged_volume.h"
#include "voxstore/progress.h"
#include "render/transfer_function.h"

namespace voxstore::render {

struct DvrRenderOptions {
  double step = 0.5;          // Δt: samples at t = i·Δt from the eye (voxels)
  double ert = 0.99;          // early ray termination once A >= ert; 1 = off
  double epsilon = 0;         // ε of block discrimination (opacity per voxel); 0 keeps the image exact
  int k = 55;                 // list bound per 2 × 2 group (§6.2.2: 40–70); 0 = baseline
  int threads = 0;            // 0 = all hardware threads
  bool preintegrate = false;  // pre-integrated 1D transfer function (§2.2.5)
  bool shading = false;       // gradient (headlight) shading
  bool prefetch = true;       // page the listed blocks in ahead of Phase II
  Progress* progress = nullptr;  // told the tiles; may cancel the frame (frame_driver.h)
  int value_bins = 256;       // discrimination table size (value × gradient magnitude)
  int gradient_bins = 64;
  int memo_slot_bits = kMaxMemoSlotBits;  // each thread's BlockMemo: 2^bits slots (render_budget.h)
};

// The volumes a frame reads: the values, and (for 2D transfer functions) the gradient
// magnitudes (gradient.h). Neither is owned.
struct DvrVolume {
  PagedVolume* values = nullptr;
  PagedVolume* gradient = nullptr;
};

struct DvrThreadWork : FrameThreadWork {
  int64_t composition_steps = 0;
};

// rays_without_hit: cast rays that composited nothing visible (α > 0); traversal_steps: nodes
// visited to leap empty space (Table 6.3).
struct DvrRenderStats : FrameStats<DvrThreadWork> {
  int64_t early_terminated = 0;            // rays stopped at A >= ert
  int64_t composition_steps = 0;           // samples composited (Table 6.3 "CP")
  int64_t composition_steps_beyond_k = 0;  // of those, composited after a full list (Table 6.2)
  // Empty space leap efficiency (Table 6.3): composition / (composition + traversal) steps.
  double EslEfficiency() const {
    const int64_t all = composition_steps + traversal_steps;
    return all > 0 ? static_cast<double>(composition_steps) / static_cast<double>(all) : 0.0;
  }
};

struct DvrRenderResult {
  Image image;
  DvrRenderStats stats;
};

// The block size `--block auto` picks for DVR in every view. Unlike the isosurface caster (whose
// close views prefer 4³ blocks, ChooseBlockSize), DVR skips transparent space inside a block at
// 2³-cell granularity through the visible-leaf masks either way, so 8³ blocks composite the same
// samples with half the traversal steps or fewer: 1.2–2.0× faster at 1024² on every shared volume,
// far and close views (bench/RESULTS.md).
constexpr int kDvrBlockSize = 8;

// Errors: invalid camera or options, a 2D transfer function without a gradient volume,
// --preintegrate with a 2D transfer function, block read failures.
Result<DvrRenderResult> RenderVolumeDvr(const DvrVolume& volume, const Camera& camera, const TransferFunction& tf,
                                        const DvrRenderOptions& options);

}  // namespace voxstore::render
