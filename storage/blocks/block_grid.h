// BlockGrid: how a volume is cut into the renderer's blocks (DESIGN.md, data model; dissertation
// §5.2.1), with the same vertex convention as MetacellGrid.
//
// A block is a subcube of b × b × b cells (b = 4 or 8). Block (i, j, k) covers the vertices
// [b·i, min(b·i + b, nx − 1)] in x (likewise y, z): one vertex of overlap with its +x/+y/+z
// neighbours, and partial blocks at the +x/+y/+z faces when (n − 1) is not a multiple of b. A
// block's samples are its (b+1)^3 vertex values, x fastest; vertices of a partial block beyond the
// volume repeat the nearest vertex inside it (clamped coordinates), so they change neither the
// block's (min, max) nor any real cell. Only the CellExtent() real cells are ever intersected.
// Block IDs are i + gx·(j + gy·k), with (gx, gy, gz) = ceil((n − 1) / b) per axis.
// Thread safety: plain value type.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "storage/base/status.h"
#include "storage/base/volume_info.h"

namespace voxstore {

// Block sizes a block file may use.
inline bool IsValidBlockSize(int b) { return b == 4 || b == 8; }

class BlockGrid {
 public:
  BlockGrid() = default;
  BlockGrid(Dims dims, int b) : dims_(dims), b_(b) {}

  const Dims& dims() const { return dims_; }
  int b() const { return b_; }
  // Blocks per axis: ceil((n - 1) / b).
  Dims counts() const { return {Ceil(dims_.x - 1), Ceil(dims_.y - 1), Ceil(dims_.z - 1)}; }
  int64_t total() const { return counts().Voxels(); }

  uint32_t Id(int64_t i, int64_t j, int64_t k) const {
    const Dims g = counts();
    return static_cast<uint32_t>(i + g.x * (j + g.y * k));
  }
  std::array<int64_t, 3> Coords(uint32_t id) const {
    const Dims g = counts();
    return {id % g.x, (id / g.x) % g.y, id / (g.x * g.y)};
  }
  // First vertex (voxel coordinates) of block `id`.
  std::array<int64_t, 3> Origin(uint32_t id) const {
    auto c = Coords(id);
    return {c[0] * b_, c[1] * b_, c[2] * b_};
  }
  // Number of real cells of block `id` along each axis (b, or fewer at the +faces).
  std::array<int, 3> CellExtent(uint32_t id) const {
    auto o = Origin(id);
    return {Extent(o[0], dims_.x), Extent(o[1], dims_.y), Extent(o[2], dims_.z)};
  }

  // Vertices per block side and per block.
  int side() const { return b_ + 1; }
  size_t ValueCount() const { return static_cast<size_t>(side()) * side() * side(); }

  // Checks dims (each >= 2), b (4 or 8) and that IDs fit in 32 bits.
  static Status Validate(Dims dims, int b);

 private:
  int64_t Ceil(int64_t cells) const { return (cells + b_ - 1) / b_; }
  int Extent(int64_t origin, int64_t n) const {
    return static_cast<int>(std::min<int64_t>(b_, n - 1 - origin));
  }
  Dims dims_;
  int b_ = 8;
};

}  // namespace voxstore
