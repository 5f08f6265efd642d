// VolumeInfo: the shape of a volume (DESIGN.md, data model).
//
// nx × ny × nz samples, x fastest, voxel centres at integer coordinates, so the volume spans
// [0, nx-1] × [0, ny-1] × [0, nz-1] in voxel space. Spacing is metadata only: all geometry is in
// voxel space.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "voxstore/scalar_type.h"
#include "voxstore/status.h"

namespace voxstore {

struct Dims {
  int64_t x = 0, y = 0, z = 0;
  int64_t Voxels() const { return x * y * z; }
  int64_t SliceVoxels() const { return x * y; }
  bool operator==(const Dims&) const = default;
};

struct VolumeInfo {
  Dims dims;
  ScalarType type = ScalarType::kUint8;
  std::array<double, 3> spacing = {1.0, 1.0, 1.0};  // physical size of a voxel step (metadata)

  int64_t SliceBytes() const { return dims.SliceVoxels() * static_cast<int64_t>(ScalarSize(type)); }
  int64_t TotalBytes() const { return dims.Voxels() * static_cast<int64_t>(ScalarSize(type)); }
};

// "512x512x361"
std::string DimsToString(const Dims& dims);
// Parses "X,Y,Z" or "XxYxZ"; every dimension must be >= 2 (a grid needs at least one cell).
Result<Dims> ParseDims(const std::string& text);
// Checks that every dimension is >= 2 and the voxel count does not overflow; names `what`.
Status ValidateDims(const Dims& dims, const std::string& what);

}  // namespace voxstore
