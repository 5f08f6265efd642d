#include "render/ray_cell_intersection.h"

#include <algorithm>
#include <cmath>

namespace voxstore::render {
namespace {

struct Cubic {
  double c[4];  // c0 + c1 s + c2 s^2 + c3 s^3
  double operator()(double s) const { return ((c[3] * s + c[2]) * s + c[1]) * s + c[0]; }
};

// Trilinear interpolant minus λ along q + s·d, as a cubic in s: the interpolation factored by axis
// (x edges are linear in s, y faces quadratic, the z interpolation cubic).
Cubic AlongRay(const CellCorners& cell, const Vec3& q, const Vec3& d, double iso) {
  const double* v = cell.v;
  // Along x: edge e = v0 + (v1 − v0)(q.x + s d.x) = e0 + e1 s, for the edges (y, z) = 00, 10, 01, 11.
  double e0[4], e1[4];
  for (int e = 0; e < 4; ++e) {
    const double dv = v[2 * e + 1] - v[2 * e];
    e0[e] = v[2 * e] + dv * q.x;
    e1[e] = dv * d.x;
  }
  // Along y: face f = edge(y=0) + (edge(y=1) − edge(y=0))(q.y + s d.y) = f0 + f1 s + f2 s², for z = 0, 1.
  double f0[2], f1[2], f2[2];
  for (int z = 0; z < 2; ++z) {
    const double a0 = e0[2 * z + 1] - e0[2 * z], a1 = e1[2 * z + 1] - e1[2 * z];
    f0[z] = e0[2 * z] + a0 * q.y;
    f1[z] = e1[2 * z] + a0 * d.y + a1 * q.y;
    f2[z] = a1 * d.y;
  }
  // Along z: face(z=0) + (face(z=1) − face(z=0))(q.z + s d.z).
  const double b0 = f0[1] - f0[0], b1 = f1[1] - f1[0], b2 = f2[1] - f2[0];
  return Cubic{{f0[0] + b0 * q.z - iso, f1[0] + b0 * d.z + b1 * q.z, f2[0] + b1 * d.z + b2 * q.z, b2 * d.z}};
}

// The cubic's Bernstein coefficients on [0, length] all lie on one side of 0 (inside: >= 0): its values
// there are convex combinations of them, so it keeps one inside-ness and has no crossing.
bool NoCrossingOnSegment(const Cubic& f, double length) {
  const double h = length / 3;
  const double b0 = f.c[0];
  const double b1 = b0 + f.c[1] * h;
  const double b2 = b1 + (f.c[1] + f.c[2] * 3 * h) * h;
  const double b3 = f(length);
  const double lo = std::min(std::min(b0, b1), std::min(b2, b3));
  const double hi = std::max(std::max(b0, b1), std::max(b2, b3));
  return lo >= 0 || hi < 0;
}

// The crossing inside a monotone piece [lo, hi] whose ends differ in inside-ness (f_lo, f_hi):
// Newton's method from the secant point, kept inside the shrinking bracket; a step that would
// leave it, or is not below half the step before, bisects instead (so it never does worse than
// bisection). Stops when a step or the bracket is below kRootTolerance.
double RootInBracket(const Cubic& f, double lo, double hi, double f_lo, double f_hi) {
  constexpr double kRootTolerance = 1e-12;
  const bool inside_lo = f_lo >= 0;
  double s = std::clamp(lo + (hi - lo) * (f_lo / (f_lo - f_hi)), lo, hi);
  double step_before = hi - lo;
  for (int it = 0; it < 100; ++it) {
    const double value = f(s);
    if (value == 0) return s;
    ((value >= 0) == inside_lo ? lo : hi) = s;
    if (hi - lo <= kRootTolerance) break;
    const double slope = (3 * f.c[3] * s + 2 * f.c[2]) * s + f.c[1];
    const double next = s - value / slope;  // slope 0 or NaN steps: rejected below
    double step = std::abs(next - s);
    if (next > lo && next < hi && step <= 0.5 * step_before) {
      s = next;
      if (step <= kRootTolerance) return s;
    } else {
      s = 0.5 * (lo + hi);
      step = 0.5 * (hi - lo);
    }
    step_before = step;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::optional<double> IntersectTrilinearCell(const CellCorners& cell, const Vec3& p, const Vec3& d, double t0,
                                             double t1, double iso) {
  if (!(t1 >= t0)) return std::nullopt;
  // Parametrise from the entry point so the cubic's coefficients stay O(1) for distant eyes.
  const Vec3 q = p + d * t0;
  const double length = t1 - t0;
  const Cubic f = AlongRay(cell, q, d, iso);
  if (NoCrossingOnSegment(f, length)) return std::nullopt;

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

  double f_lo = f(cuts[0]);
  for (int k = 0; k + 1 < n; ++k) {
    const double f_hi = f(cuts[k + 1]);
    if ((f_lo >= 0) != (f_hi >= 0)) return t0 + RootInBracket(f, cuts[k], cuts[k + 1], f_lo, f_hi);
    f_lo = f_hi;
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
