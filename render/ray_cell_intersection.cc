#include "render/ray_cell_intersection.h"

#include <algorithm>
#include <cmath>

namespace voxstore::render {
namespace {

struct Cubic {
  double c[4];  // c0 + c1 s + c2 s^2 + c3 s^3
  double operator()(double s) const { return ((c[3] * s + c[2]) * s + c[1]) * s + c[0]; }
};

// Trilinear interpolant minus λ along q + s·d, as a cubic in s.
Cubic AlongRay(const CellCorners& cell, const Vec3& q, const Vec3& d, double iso) {
  Cubic f{{-iso, 0, 0, 0}};
  for (int corner = 0; corner < 8; ++corner) {
    // Weight of the corner: product over axes of (α + β s), α + β s = q_a + s d_a or 1 − q_a − s d_a.
    double a[3], b[3];
    for (int axis = 0; axis < 3; ++axis) {
      const bool upper = (corner >> axis) & 1;
      a[axis] = upper ? q[axis] : 1 - q[axis];
      b[axis] = upper ? d[axis] : -d[axis];
    }
    const double v = cell.v[corner];
    f.c[0] += v * a[0] * a[1] * a[2];
    f.c[1] += v * (b[0] * a[1] * a[2] + a[0] * b[1] * a[2] + a[0] * a[1] * b[2]);
    f.c[2] += v * (b[0] * b[1] * a[2] + b[0] * a[1] * b[2] + a[0] * b[1] * b[2]);
    f.c[3] += v * b[0] * b[1] * b[2];
  }
  return f;
}

}  // namespace

std::optional<double> IntersectTrilinearCell(const CellCorners& cell, const Vec3& p, const Vec3& d, double t0,
                                             double t1, double iso) {
  if (!(t1 >= t0)) return std::nullopt;
  // Parametrise from the entry point so the cubic's coefficients stay O(1) for distant eyes.
  const Vec3 q = p + d * t0;
  const double length = t1 - t0;
  const Cubic f = AlongRay(cell, q, d, iso);

  // Extrema: roots of f' = 3 c3 s^2 + 2 c2 s + c1 inside (0, length), sorted.
  double cuts[4] = {0, 0, 0, 0};
  int n = 0;
  cuts[n++] = 0;
  const double A = 3 * f.c[3], B = 2 * f.c[2], C = f.c[1];
  auto add_cut = [&](double s) {
    if (s > 0 && s < length) cuts[n++] = s;
  };
  if (std::abs(A) > 1e-300) {
    const double disc = B * B - 4 * A * C;
    if (disc > 0) {
      const double root = std::sqrt(disc);
      const double q2 = -0.5 * (B + std::copysign(root, B));  // stable quadratic roots
      const double r1 = q2 / A, r2 = q2 != 0 ? C / q2 : r1;
      add_cut(std::min(r1, r2));
      add_cut(std::max(r1, r2));
    }
  } else if (std::abs(B) > 1e-300) {
    add_cut(-C / B);
  }
  cuts[n++] = length;

  for (int k = 0; k + 1 < n; ++k) {
    double lo = cuts[k], hi = cuts[k + 1];
    double f_lo = f(lo);
    const bool inside_lo = f_lo >= 0;
    if (inside_lo == (f(hi) >= 0)) continue;
    // Monotone piece with one crossing: bisect on inside-ness.
    for (int it = 0; it < 100 && hi - lo > 1e-13 * (1 + length); ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((f(mid) >= 0) == inside_lo) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return t0 + 0.5 * (lo + hi);
  }
  return std::nullopt;
}

Vec3 TrilinearGradient(const CellCorners& cell, const Vec3& q) {
  const double* v = cell.v;
  const double x = q.x, y = q.y, z = q.z;
  auto lerp = [](double a, double b, double w) { return a + (b - a) * w; };
  const double gx = lerp(lerp(v[1] - v[0], v[3] - v[2], y), lerp(v[5] - v[4], v[7] - v[6], y), z);
  const double gy = lerp(lerp(v[2] - v[0], v[3] - v[1], x), lerp(v[6] - v[4], v[7] - v[5], x), z);
  const double gz = lerp(lerp(v[4] - v[0], v[5] - v[1], x), lerp(v[6] - v[2], v[7] - v[3], x), y);
  return {gx, gy, gz};
}

}  // namespace voxstore::render
