// MetacellGrid: how a volume is cut into metacells, and the byte layout of one metacell record
// (DESIGN.md, data model; dissertation §4.2).
//
// A metacell is a subcube of m × m × m cells. Metacell (a, b, c) covers the vertices
// [m·a, min(m·a + m, nx − 1)] in x (likewise y, z): one vertex of overlap with its +x/+y/+z
// neighbours, and partial metacells at the +x/+y/+z faces when (n − 1) is not a multiple of m.
// Metacell IDs are a + gx·(b + gy·c), with (gx, gy, gz) = ceil((n − 1) / m) per axis.
//
// Record layout (stored on disk, little-endian, fixed size per store; see docs/store_format.md):
//   uint32 id | T vmin | T vmax | T values[(m+1)^3]   (x fastest, then y, then z)
// Vertices of a partial metacell beyond the volume repeat the nearest vertex inside it (clamped
// coordinates), so they change neither vmin/vmax nor any active cell; only cells whose 8 corners
// lie inside the volume are ever triangulated (CellExtent()).
// Thread safety: plain value type.
#pragma once

#include <cstddef>
#include <cstdint>

#include "storage/base/cube_grid.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"

namespace voxstore {

// Metacell sizes a store may use.
inline bool IsValidMetacellSize(int m) { return m == 4 || m == 8 || m == 16; }

class MetacellGrid : public CubeGrid {
 public:
  MetacellGrid(Dims dims, int m) : CubeGrid(dims, m) {}

  int m() const { return cube_size(); }
  // dims(), counts(), total(), Id(), Coords(), Origin(), CellExtent(), side() (vertices per record
  // side) and ValueCount() (vertices per record) come from CubeGrid.

  // Bytes of one record for samples of `type`.
  size_t RecordBytes(ScalarType type) const { return kHeaderIdBytes + (2 + ValueCount()) * ScalarSize(type); }

  // Byte offsets inside a record.
  static constexpr size_t kHeaderIdBytes = 4;
  static size_t VminOffset() { return kHeaderIdBytes; }
  static size_t VmaxOffset(ScalarType type) { return kHeaderIdBytes + ScalarSize(type); }
  static size_t ValuesOffset(ScalarType type) { return kHeaderIdBytes + 2 * ScalarSize(type); }

  // Checks dims (each >= 2), m (4, 8, 16) and that IDs fit in 32 bits.
  static Status Validate(Dims dims, int m);
};

// A metacell's span-space interval; endpoints are sample values widened to double (exact for
// every ScalarType). Active for isovalue λ when vmin < λ <= vmax.
struct MetacellInterval {
  double vmin = 0, vmax = 0;
  uint32_t id = 0;
};

}  // namespace voxstore
