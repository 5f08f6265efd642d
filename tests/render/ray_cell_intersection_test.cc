#include "render/ray_cell_intersection.h"

#include <gtest/gtest.h>

#include <random>

namespace voxstore::render {
namespace {

double Trilinear(const CellCorners& c, const Vec3& q) {
  double f = 0;
  for (int k = 0; k < 8; ++k) {
    f += c.v[k] * ((k & 1) ? q.x : 1 - q.x) * ((k & 2) ? q.y : 1 - q.y) * ((k & 4) ? q.z : 1 - q.z);
  }
  return f;
}

// Oracle: dense sampling plus bisection along the segment.
std::optional<double> Marched(const CellCorners& c, const Vec3& p, const Vec3& d, double t0, double t1, double iso) {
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
    // Segment from p to where it leaves the cell.
    double t1 = 1e9;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) t1 = std::min(t1, (1 - p[a]) / d[a]);
      if (d[a] < 0) t1 = std::min(t1, -p[a] / d[a]);
    }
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
