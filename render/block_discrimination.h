// BlockDiscrimination: the block discrimination method of dissertation §6.1.2 — classifies a
// spatial node (BONO node, block, octree node) from its (value, gradient magnitude) ranges as
// transparent, semi-transparent or diffuse in O(1), through a summed-area table built once per
// transfer function.
//
// The value domain [v_lo, v_hi] and gradient domain [g_lo, g_hi] (the volume's ranges) are cut into
// value_bins × gradient_bins closed cells. Cell (i, j) is *visible* when the transfer function's
// largest opacity over it exceeds ε, and *solid* when a lower bound of its smallest opacity exceeds
// ε. D(i, j) counts visible cells (i' <= i, j' <= j) and S(i, j) solid ones. A node whose ranges
// cover cells [i0, i1] × [j0, j1] has Δ = D(i1, j1) − D(i0−1, j1) − D(i1, j0−1) + D(i0−1, j0−1)
// (eq. 6.1): Δ = 0 → transparent, every cell solid → diffuse, otherwise semi-transparent.
// Transparent is exact: every (v, g) in the node's ranges has opacity <= ε (cells are widened by
// a relative 1e-9 against rounding), so with ε = 0 a transparent node contributes nothing.
// Empty ranges (nodes beyond the volume) are transparent.
// Immutable after construction; thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "index/spatial/value_range.h"
#include "render/transfer_function.h"

namespace voxstore::render {

enum class BlockClass : uint8_t { kTransparent, kSemiTransparent, kDiffuse };

class BlockDiscrimination {
 public:
  // `gradient` is ignored (one bin) when the transfer function does not use gradients.
  BlockDiscrimination(const TransferFunction& tf, index::ValueRange value, index::ValueRange gradient,
                      double epsilon, int value_bins = 256, int gradient_bins = 64);

  BlockClass Classify(const index::ValueRange& value, const index::ValueRange& gradient) const;
  // Whether every cell that the ranges cover is visible, so that no NonEmpty sub-range of them
  // (a node's child) is transparent; false for empty ranges.
  bool AllVisible(const index::ValueRange& value, const index::ValueRange& gradient) const;
  // Whether the ranges are not empty (empty ones, of nodes beyond the volume, are transparent); the
  // gradient range counts only where gradients are binned.
  bool NonEmpty(const index::ValueRange& value, const index::ValueRange& gradient) const {
    return value.vmin <= value.vmax && (ng_ == 1 || gradient.vmin <= gradient.vmax);
  }

  int value_bins() const { return nv_; }
  int gradient_bins() const { return ng_; }

 private:
  struct Axis {
    double lo = 0, width = 0;  // 0: one value (a degenerate domain)
    double inv_width = 0, last = 0;  // 1 / width (0 for width 0), bins − 1
    int bins = 1;
    int Bin(double x) const;
  };
  // Count of a table over cells [i0, i1] × [j0, j1] (eq. 6.1); tables have a zero row/column 0.
  int64_t Count(const std::vector<int32_t>& table, int i0, int i1, int j0, int j1) const;
  // The cells [*i0, *i1] × [*j0, *j1] the ranges cover; false for empty ranges.
  bool Cells(const index::ValueRange& value, const index::ValueRange& gradient, int* i0, int* i1, int* j0,
             int* j1) const;

  Axis v_, g_;
  int nv_, ng_;
  std::vector<int32_t> visible_;  // (nv+1) × (ng+1) prefix counts, D of the text
  std::vector<int32_t> solid_;
};

}  // namespace voxstore::render
