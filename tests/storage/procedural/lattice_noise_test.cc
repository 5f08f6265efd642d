// ValueNoiseRows against a direct evaluation of Fade-weighted trilinear value noise.
#include "storage/procedural/lattice_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace voxstore::procedural {
namespace {

double Quintic(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

double LatticeValue(uint64_t seed, int64_t i, int64_t j, int64_t k) {
  return static_cast<double>(HashPoint(seed, i, j, k) >> 40) / 16777216.0 * 2 - 1;
}

double DirectNoise(uint64_t seed, double x, double y, double z) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const double tx = Quintic(x - fx), ty = Quintic(y - fy), tz = Quintic(z - fz);
  double sum = 0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
    const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
    sum += w * LatticeValue(seed, static_cast<int64_t>(fx) + dx, static_cast<int64_t>(fy) + dy,
                            static_cast<int64_t>(fz) + dz);
  }
  return sum;
}

TEST(ValueNoiseRowsTest, MatchesDirectTrilinearEvaluation) {
  const double x0 = -3.7, dx = 0.23;
  const int64_t n = 100;
  const ValueNoiseRows rows(x0, dx, n);
  std::vector<float> out(n, 0.5f), corners;
  rows.AddRow(42, 5.3, -2.6, 0.75f, 0, n, out.data(), &corners);
  for (int64_t i = 0; i < n; ++i) {
    EXPECT_NEAR(out[i], 0.5 + 0.75 * DirectNoise(42, x0 + i * dx, 5.3, -2.6), 1e-5) << "i " << i;
  }
}

TEST(ValueNoiseRowsTest, SubRangeTouchesOnlyItsVoxelsAndMatchesTheFullRow) {
  const ValueNoiseRows rows(0.4, 0.3, 60);
  std::vector<float> full(60, 0.0f), part(60, 0.0f), corners;
  rows.AddRow(5, 1.5, 2.5, 1.0f, 0, 60, full.data(), &corners);
  rows.AddRow(5, 1.5, 2.5, 1.0f, 17, 29, part.data(), &corners);
  for (int64_t i = 0; i < 60; ++i) {
    if (i >= 17 && i < 29) {
      EXPECT_EQ(part[i], full[i]) << "i " << i;
    } else {
      EXPECT_EQ(part[i], 0.0f) << "i " << i;
    }
  }
}

TEST(ValueNoiseRowsTest, InterpolatesLatticeValuesExactlyAtLatticePoints) {
  const ValueNoiseRows rows(2.0, 1.0, 5);
  std::vector<float> out(5, 0.0f), corners;
  rows.AddRow(9, 3.0, 4.0, 1.0f, 0, 5, out.data(), &corners);
  for (int64_t i = 0; i < 5; ++i) EXPECT_NEAR(out[i], LatticeValue(9, 2 + i, 3, 4), 1e-6);
}

TEST(ValueNoiseRowsTest, StaysInsideUnitInterval) {
  const ValueNoiseRows rows(0.1, 0.37, 1000);
  std::vector<float> out(1000, 0.0f), corners;
  rows.AddRow(1, 0.5, 0.5, 1.0f, 0, 1000, out.data(), &corners);
  for (float v : out) {
    EXPECT_GE(v, -1.0f);
    EXPECT_LE(v, 1.0f);
  }
}

}  // namespace
}  // namespace voxstore::procedural
