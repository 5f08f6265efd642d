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

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "storage/base/scalar_type.h"
#include "storage/base/status.h"
#include "storage/base/volume_info.h"

namespace voxstore {

// Metacell sizes a store may use.
inline bool IsValidMetacellSize(int m) { return m == 4 || m == 8 || m == 16; }

class MetacellGrid {
 public:
  MetacellGrid(Dims dims, int m) : dims_(dims), m_(m) {}

  const Dims& dims() const { return dims_; }
  int m() const { return m_; }
  // Metacells per axis: ceil((n - 1) / m).
  Dims counts() const { return {Ceil(dims_.x - 1), Ceil(dims_.y - 1), Ceil(dims_.z - 1)}; }
  int64_t total() const { return counts().Voxels(); }

  uint32_t Id(int64_t a, int64_t b, int64_t c) const {
    const Dims g = counts();
    return static_cast<uint32_t>(a + g.x * (b + g.y * c));
  }
  std::array<int64_t, 3> Coords(uint32_t id) const {
    const Dims g = counts();
    return {id % g.x, (id / g.x) % g.y, id / (g.x * g.y)};
  }
  // First vertex (voxel coordinates) of metacell `id`.
  std::array<int64_t, 3> Origin(uint32_t id) const {
    auto c = Coords(id);
    return {c[0] * m_, c[1] * m_, c[2] * m_};
  }
  // Number of real cells of metacell `id` along each axis (m, or fewer at the +faces).
  std::array<int, 3> CellExtent(uint32_t id) const {
    auto o = Origin(id);
    return {Extent(o[0], dims_.x), Extent(o[1], dims_.y), Extent(o[2], dims_.z)};
  }

  // Vertices per record side, and bytes of one record for samples of `type`.
  int side() const { return m_ + 1; }
  size_t ValueCount() const { return static_cast<size_t>(side()) * side() * side(); }
  size_t RecordBytes(ScalarType type) const { return kHeaderIdBytes + (2 + ValueCount()) * ScalarSize(type); }

  // Byte offsets inside a record.
  static constexpr size_t kHeaderIdBytes = 4;
  static size_t VminOffset() { return kHeaderIdBytes; }
  static size_t VmaxOffset(ScalarType type) { return kHeaderIdBytes + ScalarSize(type); }
  static size_t ValuesOffset(ScalarType type) { return kHeaderIdBytes + 2 * ScalarSize(type); }

  // Checks dims (each >= 2), m (4, 8, 16) and that IDs fit in 32 bits.
  static Status Validate(Dims dims, int m);

 private:
  int64_t Ceil(int64_t cells) const { return (cells + m_ - 1) / m_; }
  int Extent(int64_t origin, int64_t n) const {
    return static_cast<int>(std::min<int64_t>(m_, n - 1 - origin));
  }
  Dims dims_;
  int m_;
};

// A metacell's span-space interval; endpoints are sample values widened to double (exact for
// every ScalarType). Active for isovalue λ when vmin < λ <= vmax.
struct MetacellInterval {
  double vmin = 0, vmax = 0;
  uint32_t id = 0;
};

}  // namespace voxstore
