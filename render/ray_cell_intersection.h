// Exact intersection of a ray with the isosurface of one trilinear cell (Marmitt et al. 2004):
// along the ray the trilinear interpolant is a cubic in t. A segment whose cubic has all Bernstein
// coefficients on one side of λ has no crossing (convex hull) and is rejected at once; otherwise the
// cubic's extrema split the segment into monotone pieces, the first piece whose ends lie on
// different sides of λ holds the first crossing, and a safeguarded Newton iteration inside that
// bracket pins it down to ~1e-12 voxel. Not a sampled approximation: every sign change of odd
// multiplicity is found.
// "Inside" is value >= λ (DESIGN.md); a crossing is a change of inside-ness along the ray.
// Pure functions; thread-safe.
#pragma once

#include <optional>

#include "voxstore/vec3.h"

namespace voxstore::render {

// The eight corner values of a cell, corner c = x + 2y + 4z (x, y, z in {0, 1}).
struct CellCorners {
  double v[8];
};

// First crossing of λ by the trilinear interpolant on the ray p + t·d for t in [t0, t1], where p is
// the ray origin relative to the cell's corner 0 (the cell is [0,1]^3). Returns t, or nullopt.
// The result depends only on (corners, p, d, t0, t1, λ).
std::optional<double> IntersectTrilinearCell(const CellCorners& cell, const Vec3& p, const Vec3& d, double t0,
                                             double t1, double iso);

// Gradient of the trilinear interpolant at local point q in [0,1]^3. Inside a trilinear cell a
// central difference along an axis equals this exact partial derivative.
Vec3 TrilinearGradient(const CellCorners& cell, const Vec3& q);

}  // namespace voxstore::render
