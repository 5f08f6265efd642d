// Gradient magnitude blocks for 2D transfer functions (dissertation §6.1.1).
//
// The gradient at a vertex is the central difference on the *global* grid,
// (f(x+1) − f(x−1)) / 2 per axis, one-sided (f(x+1) − f(x) or f(x) − f(x−1)) at the volume's
// border, so it does not depend on block boundaries. A block's vertices need one layer beyond the
// block; along each axis only the face neighbours hold it, so computing a block reads it and up to
// six neighbours through the value volume's cache. Inside a cell, the DVR sampler interpolates the
// vertex magnitudes trilinearly, so every sample's magnitude lies in its cell's (min, max) — the
// ranges the octrees and the BONO tree hold.
//
// NewGradientMagnitudeSource() is a BlockSource of such magnitude blocks (float), so a PagedVolume
// over it gives the (h_min, h_max) BONO tree (same shape as the value tree: node i of one is node i
// of the other), per-block octrees and an LRU cache for free. Its per-block ranges (the
// pre-processing of §6.1.1) are those the ingest recorded (BlockSource::RecordedGradientRanges:
// blocks paged from a store's bricks with b >= m), so the first frame computes only the gradient
// blocks its rays reach; otherwise (block files of an earlier store, 4³ blocks of 8³ metacells,
// volumes in memory) one pass over all blocks at construction computes them.
// Thread safety: the source's methods are safe to call concurrently; it uses (does not own) the
// value volume, which must outlive it.
#pragma once

#include <memory>

#include "render/block_source.h"
#include "render/paged_volume.h"

namespace voxstore::render {

// Gradient magnitudes of block `id`'s (b+1)^3 vertices (x fastest; vertices beyond the volume
// repeat the nearest vertex inside) into `out`.
Status ComputeGradientMagnitudes(PagedVolume* values, uint32_t id, float* out);

// The magnitude blocks of `values`, with their recorded ranges, or else ranges from
// NewGradientMagnitudeSourceByPass's pass.
Result<std::unique_ptr<BlockSource>> NewGradientMagnitudeSource(PagedVolume* values, int threads);
// The same with ranges from a pass that reads every block once (with `threads` threads), whatever
// was recorded (the reference the recorded ranges are tested against).
Result<std::unique_ptr<BlockSource>> NewGradientMagnitudeSourceByPass(PagedVolume* values, int threads);

// A PagedVolume over NewGradientMagnitudeSource(values), with its own cache budget.
Result<std::unique_ptr<PagedVolume>> OpenGradientVolume(PagedVolume* values, size_t cache_budget_bytes, int threads);

}  // namespace voxstore::render
