// The procedural sources (voxstore/procedural_source.h: the kinds, ProceduralSpec,
// MakeProceduralSource) and the exact formulas of the analytic kinds, which tests check against.
#pragma once

#include "voxstore/procedural_source.h"

namespace voxstore {

// "sphere": with c = ((nx − 1)/2, (ny − 1)/2, (nz − 1)/2) the volume centre and R = |c| (the
// distance from the centre to a corner voxel),
//   u(p) = 1 − |p − c| / R,
// so the centre holds hi and the eight corners hold lo. The isosurface at value λ is the sphere
// around c of radius
//   r(λ) = R · (1 − (λ − lo) / (hi − lo))      (float32: lo = 0, hi = 1),
// exactly for float32; for integer types the stored values are rounded, which moves the surface by
// at most R / (2 (hi − lo)) voxels. SphereIsoRadius() evaluates r(λ).
double SphereIsoRadius(const Dims& dims, ScalarType type, double iso);

// "marschner-lobb": voxel i of an axis with n samples maps to s = −1 + 2i/(n − 1), and
//   u(x, y, z) = (1 − sin(πz/2) + α (1 + cos(2π f_M cos(π r / 2)))) / (2 (1 + α)),
//   r = sqrt(x² + y²), f_M = 6, α = 0.25,
// which lies in [0, 1] (Marschner & Lobb, "An evaluation of reconstruction filters for volume
// rendering", 1994).
inline constexpr double kMarschnerLobbFm = 6.0;
inline constexpr double kMarschnerLobbAlpha = 0.25;

}  // namespace voxstore
