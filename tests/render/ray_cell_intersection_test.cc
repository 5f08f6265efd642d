#include "render/ray_cell_intersection.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace voxstore::render {
namespace {

double Trilinear(const CellCorners& c, const Vec3& q) {
  double f = 0;
  for (int k = 0; k < 8; ++k) {
    f += c.v[k] * ((k & 1) ? q.x : 1 - q.x) * ((k & 2) ? q.y : 1 - q.y) * ((k & 4) ? q.z : 1 - q.z);
  }
  return f;
}

// The ray parameter at which p + t·d leaves the unit cell (p inside it or on the ray towards it).
double CellExit(const Vec3& p, const Vec3& d) {
  double t1 = 1e9;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t1 = std::min(t1, (1 - p[a]) / d[a]);
    if (d[a] < 0) t1 = std::min(t1, -p[a] / d[a]);
  }
  return t1;
}

// Oracle: dense sampling plus bisection along the segment.
std::optional<double> Marched(const CellCorners& c, const Vec3& p, const Vec3& d, double t0, double t1,
                              double iso) {
  const int steps = 20000;
  auto inside = [&](double t) { return Trilinear(c, p + d * t) >= iso; };
  const bool start = inside(t0);
  double prev = t0;
  for (int s = 1; s <= steps; ++s) {
    const double t = t0 + (t1 - t0) * s / steps;
    if (inside(t) != start) {
      double lo = prev, hi = t;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (inside(mid) == start ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    prev = t;
  }
  return std::nullopt;
}

TEST(RayCellIntersectionTest, FindsThePlaneOfALinearField) {
  CellCorners c;
  for (int k = 0; k < 8; ++k) c.v[k] = (k & 1) ? 1.0 : 0.0;  // f = x
  const Vec3 p{-5, 0.5, 0.5}, d{1, 0, 0};
  auto t = IntersectTrilinearCell(c, p, d, 5, 6, 0.3);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 5.3, 1e-12);
  EXPECT_FALSE(IntersectTrilinearCell(c, p, d, 5, 6, 1.5));
}

TEST(RayCellIntersectionTest, ReturnsTheFirstOfSeveralCrossings) {
  // Along the diagonal the field is the Bernstein cubic (1, -2, 3, 0), which crosses 0.2 three times.
  CellCorners c{{1, -2, -2, 3, -2, 3, 3, 0}};
  const Vec3 p{0, 0, 0}, d = Normalize(Vec3{1, 1, 1});
  const double len = std::sqrt(3.0);
  auto t = IntersectTrilinearCell(c, p, d, 0, len, 0.2);
  auto oracle = Marched(c, p, d, 0, len, 0.2);
  ASSERT_TRUE(t);
  ASSERT_TRUE(oracle);
  EXPECT_NEAR(*t, *oracle, 1e-6);
  auto second = Marched(c, p, d, *oracle + 1e-3, len, 0.2);
  ASSERT_TRUE(second);
  EXPECT_GT(*second, *t + 0.1);
  auto from_second = IntersectTrilinearCell(c, p, d, *oracle + 1e-3, len, 0.2);
  ASSERT_TRUE(from_second);
  EXPECT_NEAR(*from_second, *second, 1e-6);
}

TEST(RayCellIntersectionTest, AgreesWithDenseMarchingOnRandomCells) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1), dir(-1, 1);
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    CellCorners c;
    for (double& v : c.v) v = u(rng);
    const Vec3 p{u(rng), u(rng), u(rng)};
    Vec3 d = Normalize(Vec3{dir(rng), dir(rng), dir(rng)});
    const double t1 = CellExit(p, d);  // the segment from p to where it leaves the cell
    const double iso = 0.3 + 0.4 * u(rng);
    auto t = IntersectTrilinearCell(c, p, d, 0, t1, iso);
    auto oracle = Marched(c, p, d, 0, t1, iso);
    ASSERT_EQ(t.has_value(), oracle.has_value()) << "trial " << trial;
    if (t) {
      ++hits;
      EXPECT_NEAR(*t, *oracle, 1e-6) << "trial " << trial;
      EXPECT_NEAR(Trilinear(c, p + d * *t), iso, 1e-9);
    }
  }
  EXPECT_GT(hits, 200);
}

// The first crossing of the segment by bisection in long double on the trilinear interpolant,
// after dense sampling found the first sample past a change of inside-ness (precise oracle).
std::optional<double> BisectedPrecisely(const CellCorners& c, const Vec3& p, const Vec3& d, double t0,
                                        double t1, double iso) {
  auto inside = [&](long double t) {
    long double f = 0;
    for (int k = 0; k < 8; ++k) {
      long double w = c.v[k];
      for (int a = 0; a < 3; ++a) {
        const long double x = static_cast<long double>(p[a]) + static_cast<long double>(d[a]) * t;
        w *= ((k >> a) & 1) ? x : 1 - x;
      }
      f += w;
    }
    return f >= iso;
  };
  const int steps = 20000;
  const bool start = inside(t0);
  long double prev = t0;
  for (int s = 1; s <= steps; ++s) {
    const long double t = t0 + (static_cast<long double>(t1) - t0) * s / steps;
    if (inside(t) != start) {
      long double lo = prev, hi = t;
      for (int it = 0; it < 120; ++it) {
        const long double mid = 0.5L * (lo + hi);
        (inside(mid) == start ? lo : hi) = mid;
      }
      return static_cast<double>(0.5L * (lo + hi));
    }
    prev = t;
  }
  return std::nullopt;
}

TEST(RayCellIntersectionTest, NewtonRootMatchesPreciseBisectionOnRandomCells) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(0, 1), dir(-1, 1);
  int hits = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    CellCorners c;
    for (double& v : c.v) v = u(rng);
    // Rays from outside the cell, entering at t0 = 2 (distant-eye parametrisation).
    const Vec3 inner{u(rng), u(rng), u(rng)};
    const Vec3 d = Normalize(Vec3{dir(rng), dir(rng), dir(rng)});
    const Vec3 p = inner - d * 2.0;
    const double t1 = CellExit(p, d);
    const double iso = 0.3 + 0.4 * u(rng);
    auto t = IntersectTrilinearCell(c, p, d, 2.0, t1, iso);
    auto oracle = BisectedPrecisely(c, p, d, 2.0, t1, iso);
    ASSERT_EQ(t.has_value(), oracle.has_value()) << "trial " << trial;
    if (t) {
      ++hits;
      EXPECT_NEAR(*t, *oracle, 1e-9) << "trial " << trial;
    }
  }
  EXPECT_GT(hits, 200);
}

// A cell whose field along the main diagonal (u, u, u), u in [0, 1], is λ + a·(u − r0)(u − r1)(u − r2):
// the diagonal's cubic has Bernstein coefficients (v0, (v1 + v2 + v4)/3, (v3 + v5 + v6)/3, v7).
CellCorners DiagonalCubic(double iso, double a, double r0, double r1, double r2) {
  // Power coefficients of a·(u − r0)(u − r1)(u − r2) + λ.
  const double p0 = -a * r0 * r1 * r2 + iso, p1 = a * (r0 * r1 + r0 * r2 + r1 * r2), p2 = -a * (r0 + r1 + r2),
               p3 = a;
  const double b0 = p0, b1 = p0 + p1 / 3, b2 = p0 + 2 * p1 / 3 + p2 / 3, b3 = p0 + p1 + p2 + p3;
  return CellCorners{{b0, b1, b1, b2, b1, b2, b2, b3}};
}

TEST(RayCellIntersectionTest, FirstRootOfKnownCubicsIncludingNearTangentAndTripleCrossings) {
  const Vec3 p{0, 0, 0}, d = Normalize(Vec3{1, 1, 1});
  const double len = std::sqrt(3.0);
  struct Case {
    double a, r0, r1, r2;
    double first;       // expected first crossing in u, or -1 for none
    double touch = -1;  // an exact tangency before it: rounding decides whether it counts
  };
  for (const Case& c : std::vector<Case>{
           {1.0, 0.2, 0.5, 0.8, 0.2},                        // three crossings
           {-2.0, 0.15, 0.55, 0.9, 0.15},                    // three crossings, decreasing first
           {1.0, 0.4999, 0.5001, 3.0, 0.4999},               // two crossings 2e-4 apart (near tangent)
           {1.0, 0.5 - 1e-6, 0.5 + 1e-6, -2.0, 0.5 - 1e-6},  // two crossings 2e-6 apart
           {1.0, 0.3, 0.3, 0.7, 0.7, 0.3},                   // double root at 0.3 (a touch), then 0.7
           {1.0, 0.6, 0.6, 0.6, 0.6},                        // triple root: an inflexion crossing
           {1.0, 1.3, 1.5, -0.5, -1},                        // roots outside the segment
       }) {
    const double iso = 0.5;
    const CellCorners cell = DiagonalCubic(iso, c.a, c.r0, c.r1, c.r2);
    auto t = IntersectTrilinearCell(cell, p, d, 0, len, iso);
    if (c.first < 0) {
      EXPECT_FALSE(t) << c.r0;
      continue;
    }
    ASSERT_TRUE(t) << c.r0;
    // A root of multiplicity m is determined to about (1e-16)^(1/m) only.
    const double tolerance = c.r0 == 0.6 ? 1e-5 : 1e-9;
    const bool at_touch = c.touch >= 0 && std::abs(*t / len - c.touch) < 1e-7;
    if (!at_touch) {
      EXPECT_NEAR(*t / len, c.first, tolerance) << c.r0 << " " << c.r1;
    }
  }
}

TEST(RayCellIntersectionTest, GradientIsTheExactDerivative) {
  CellCorners c{{0.1, 0.7, 0.3, 0.9, 0.2, 0.4, 0.8, 0.6}};
  const Vec3 q{0.3, 0.6, 0.2};
  const Vec3 g = TrilinearGradient(c, q);
  const double h = 1e-6;
  EXPECT_NEAR(g.x, (Trilinear(c, q + Vec3{h, 0, 0}) - Trilinear(c, q - Vec3{h, 0, 0})) / (2 * h), 1e-8);
  EXPECT_NEAR(g.y, (Trilinear(c, q + Vec3{0, h, 0}) - Trilinear(c, q - Vec3{0, h, 0})) / (2 * h), 1e-8);
  EXPECT_NEAR(g.z, (Trilinear(c, q + Vec3{0, 0, h}) - Trilinear(c, q - Vec3{0, 0, h})) / (2 * h), 1e-8);
}

}  // namespace
}  // namespace voxstore::render
