// The "marschner-lobb" kind against the published formula (f_M = 6, α = 0.25).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "storage/procedural/procedural_source.h"
#include "tests/storage/procedural/procedural_test_util.h"

namespace voxstore {
namespace {

using testing::ReadAll;
using testing::Spec;

constexpr double kPi = 3.14159265358979323846;

// Marschner & Lobb (1994), eq. for ρ(x, y, z) on [−1, 1]^3.
double MarschnerLobb(double x, double y, double z) {
  const double fm = 6, alpha = 0.25;
  const double rho_r = std::cos(2 * kPi * fm * std::cos(kPi * std::hypot(x, y) / 2));
  return (1 - std::sin(kPi * z / 2) + alpha * (1 + rho_r)) / (2 * (1 + alpha));
}

TEST(MarschnerLobbSourceTest, MatchesFormulaAtSamplePoints) {
  const Dims d{41, 33, 25};
  const std::vector<float> f = ReadAll<float>(Spec("marschner-lobb", d, ScalarType::kFloat32));
  const std::vector<uint8_t> b = ReadAll<uint8_t>(Spec("marschner-lobb", d, ScalarType::kUint8));
  for (int64_t z = 0; z < d.z; z += 4) {
    for (int64_t y = 0; y < d.y; y += 4) {
      for (int64_t x = 0; x < d.x; x += 5) {
        const double expected = MarschnerLobb(-1 + 2.0 * x / 40, -1 + 2.0 * y / 32, -1 + 2.0 * z / 24);
        const size_t i = static_cast<size_t>((z * d.y + y) * d.x + x);
        EXPECT_NEAR(f[i], expected, 1e-6) << x << "," << y << "," << z;
        EXPECT_NEAR(b[i], 255 * expected, 0.5 + 1e-4) << x << "," << y << "," << z;
      }
    }
  }
}

TEST(MarschnerLobbSourceTest, CornersOfTheCubeHoldKnownValues) {
  // z = −1: 1 − sin(−π/2) = 2; at x = y = 0, ρ_r = cos(12π) = 1, so ρ = (2 + 0.5) / 2.5 = 1.
  const Dims d{3, 3, 3};
  const std::vector<float> f = ReadAll<float>(Spec("marschner-lobb", d, ScalarType::kFloat32));
  EXPECT_NEAR(f[4], 1.0, 1e-6);          // (0, 0, −1)
  EXPECT_NEAR(f[2 * 9 + 4], 0.2, 1e-6);  // (0, 0, 1): (0 + 0.5) / 2.5
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  EXPECT_GE(*lo, 0.0f);
  EXPECT_LE(*hi, 1.0f);
}

}  // namespace
}  // namespace voxstore
