// NewBrickBlockSource: the renderer's blocks of b³ cells paged straight from a time step's bricks
// (index/step/step_metacells.h), so that a store keeps one copy of its data.
//
// With b == m a block is a metacell: the same (m+1)³ samples, clamped alike at the +x/+y/+z faces,
// decoded from its record, or filled with its value when it is constant (no brick holds those; the
// metacell map's BONO leaves do). ReadBlocks() reads a batch in file order, partition by partition,
// with the brick reader's coalesced requests in flight, so a prefetched frame is a few long reads.
// With b != m (a 4³ block of a store of 8³ metacells, or an 8³ block of 4³ metacells) each block's
// vertices are gathered from the metacells holding them (b < m: one; b > m: up to 8) through a small
// cache of decoded metacells. Ranges are exact: for b < m the metacell map's sub-block ranges, for
// b > m the union of the metacells' ranges (they cover the block's vertices exactly).
// Thread safety: every method may be called concurrently; the step is shared, not copied.
#pragma once

#include <memory>

#include "index/step/step_metacells.h"
#include "render/block_source.h"

namespace voxstore::render {

// REQUIRES: !step->parts.empty(); b is 4 or 8.
std::unique_ptr<BlockSource> NewBrickBlockSource(std::shared_ptr<const index::StepMetacells> step, int b);

}  // namespace voxstore::render
