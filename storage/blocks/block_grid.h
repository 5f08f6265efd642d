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

#include "storage/base/cube_grid.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"

namespace voxstore {

// Block sizes a block file may use.
inline bool IsValidBlockSize(int b) { return b == 4 || b == 8; }

class BlockGrid : public CubeGrid {
 public:
  BlockGrid() : CubeGrid(Dims{}, 8) {}
  BlockGrid(Dims dims, int b) : CubeGrid(dims, b) {}

  int b() const { return cube_size(); }
  // dims(), counts(), total(), Id(), Coords(), Origin(), CellExtent(), side() (vertices per block
  // side) and ValueCount() (vertices per block) come from CubeGrid.

  // Checks dims (each >= 2), b (4 or 8) and that IDs fit in 32 bits.
  static Status Validate(Dims dims, int b);
};

}  // namespace voxstore
