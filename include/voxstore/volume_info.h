// VolumeInfo: the shape of a volume (DESIGN.md, data model).
//
// nx × ny × nz samples, x fastest, voxel centres at integer coordinates, so the volume spans
// [0, nx-1] × [0, ny-1] × [0, nz-1] in voxel space. Spacing, the world frame and the rescale are
// metadata only, kept from the source: all geometry is in voxel space, and meshes are written in
// world units only when asked (`query --units world`).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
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

// Where the source put its voxels: the centre of voxel (i, j, k) lies at voxel_to_world · (i, j, k, 1)
// in the source's world, a 3 × 4 affine, row-major, spacing included: NIfTI's sform (or qform, as
// nibabel's `affine`), DICOM's patient coordinates (ImagePositionPatient, ImageOrientationPatient).
struct WorldFrame {
  std::array<double, 12> voxel_to_world = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  std::string space;  // the world's axes: "RAS" (NIfTI), "LPS" (DICOM patient coordinates)
  bool operator==(const WorldFrame&) const = default;
};

// The mapping the source asked for and ingest applied: sample = slope · stored + intercept (NIfTI
// scl_slope/scl_inter, DICOM Rescale Slope/Intercept).
struct ValueRescale {
  double slope = 1, intercept = 0;
  bool operator==(const ValueRescale&) const = default;
};

struct VolumeInfo {
  Dims dims;
  ScalarType type = ScalarType::kUint8;
  std::array<double, 3> spacing = {1.0, 1.0, 1.0};  // physical size of a voxel step (metadata)
  std::optional<WorldFrame> world;      // absent: the source placed nothing (world = voxel · spacing)
  std::optional<ValueRescale> rescale;  // absent: samples are the source's values

  int64_t SliceBytes() const { return dims.SliceVoxels() * static_cast<int64_t>(ScalarSize(type)); }
  int64_t TotalBytes() const { return dims.Voxels() * static_cast<int64_t>(ScalarSize(type)); }
};

// The world frame's affine, or diag(spacing) where the source gave none.
std::array<double, 12> VoxelToWorld(const VolumeInfo& info);

// "512x512x361"
std::string DimsToString(const Dims& dims);
// Parses "X,Y,Z" or "XxYxZ"; every dimension must be >= 2 (a grid needs at least one cell).
Result<Dims> ParseDims(const std::string& text);
// Checks that every dimension is >= 2 and the voxel count does not overflow; names `what`.
Status ValidateDims(const Dims& dims, const std::string& what);

}  // namespace voxstore
