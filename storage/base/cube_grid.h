// CubeGrid: a vertex grid of dims cut into cubes of s × s × s cells with one vertex of overlap —
// the arithmetic that MetacellGrid (storage/metacell/metacell_grid.h) and BlockGrid
// (storage/blocks/block_grid.h) share; each of them documents its own cubes.
//
// Cube (i, j, k) covers the vertices [s·i, min(s·i + s, nx − 1)] in x (likewise y, z), so the
// cubes at the +x/+y/+z faces are partial when (n − 1) is not a multiple of s. Cube IDs are
// i + gx·(j + gy·k), with (gx, gy, gz) = ceil((n − 1) / s) per axis.
// Thread safety: plain value type.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "voxstore/status.h"
#include "voxstore/volume_info.h"

namespace voxstore {

class CubeGrid {
 public:
  CubeGrid(Dims dims, int s) : dims_(dims), s_(s) {}

  const Dims& dims() const { return dims_; }
  // Cells per cube side.
  int cube_size() const { return s_; }
  // Cubes per axis: ceil((n - 1) / s).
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
  // First vertex (voxel coordinates) of cube `id`.
  std::array<int64_t, 3> Origin(uint32_t id) const {
    auto c = Coords(id);
    return {c[0] * s_, c[1] * s_, c[2] * s_};
  }
  // Number of real cells of cube `id` along each axis (s, or fewer at the +faces).
  std::array<int, 3> CellExtent(uint32_t id) const {
    auto o = Origin(id);
    return {Extent(o[0], dims_.x), Extent(o[1], dims_.y), Extent(o[2], dims_.z)};
  }

  // Vertices per cube side and per cube.
  int side() const { return s_ + 1; }
  size_t ValueCount() const { return static_cast<size_t>(side()) * side() * side(); }

 protected:
  // Checks dims (each >= 2), that `size_ok` (else "<name> size S: expected <sizes>") and that the
  // IDs of cubes of size s fit in 32 bits.
  static Status ValidateCubes(Dims dims, int s, bool size_ok, std::string_view name, std::string_view sizes);

 private:
  int64_t Ceil(int64_t cells) const { return (cells + s_ - 1) / s_; }
  int Extent(int64_t origin, int64_t n) const { return static_cast<int>(std::min<int64_t>(s_, n - 1 - origin)); }
  Dims dims_;
  int s_;
};

}  // namespace voxstore
