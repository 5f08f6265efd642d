// The "sphere" kind against its analytic formula (procedural_source.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "storage/procedural/procedural_source.h"
#include "tests/storage/procedural/procedural_test_util.h"

namespace voxstore {
namespace {

using testing::ReadAll;
using testing::Spec;

constexpr Dims kDims{21, 26, 31};

// The unit field, written out independently: 1 − distance to the centre / distance centre→corner.
double Unit(double x, double y, double z) {
  const double cx = 10, cy = 12.5, cz = 15;
  const double corner = std::sqrt(cx * cx + cy * cy + cz * cz);
  return 1 - std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz)) / corner;
}

template <typename T>
void ExpectMatchesFormula(ScalarType type, double lo, double hi, double tolerance) {
  const std::vector<T> v = ReadAll<T>(Spec("sphere", kDims, type));
  for (int64_t z = 0; z < kDims.z; z += 3) {
    for (int64_t y = 0; y < kDims.y; y += 5) {
      for (int64_t x = 0; x < kDims.x; x += 2) {
        const double expected = lo + Unit(x, y, z) * (hi - lo);
        EXPECT_NEAR(v[(z * kDims.y + y) * kDims.x + x], expected, tolerance)
            << ScalarTypeName(type) << " at " << x << "," << y << "," << z;
      }
    }
  }
}

TEST(SphereSourceTest, MatchesFormulaForEveryType) {
  ExpectMatchesFormula<float>(ScalarType::kFloat32, 0, 1, 1e-6);
  ExpectMatchesFormula<uint8_t>(ScalarType::kUint8, 0, 255, 0.5 + 1e-6);
  ExpectMatchesFormula<uint16_t>(ScalarType::kUint16, 0, 65535, 0.51);
  ExpectMatchesFormula<int16_t>(ScalarType::kInt16, -32768, 32767, 0.51);
}

TEST(SphereSourceTest, CentreHoldsMaximumAndCornersMinimum) {
  const Dims d{5, 5, 5};
  const std::vector<uint8_t> v = ReadAll<uint8_t>(Spec("sphere", d));
  EXPECT_EQ(v[(2 * 5 + 2) * 5 + 2], 255);
  EXPECT_EQ(v.front(), 0);
  EXPECT_EQ(v.back(), 0);
}

TEST(SphereSourceTest, IsoRadiusInvertsTheField) {
  // The field at distance r(λ) from the centre equals λ.
  for (double iso : {0.1, 0.5, 0.9}) {
    const double r = SphereIsoRadius(kDims, ScalarType::kFloat32, iso);
    EXPECT_NEAR(Unit(10 + r, 12.5, 15), iso, 1e-12);
  }
  const double r = SphereIsoRadius(kDims, ScalarType::kUint8, 127.5);
  EXPECT_NEAR(255 * Unit(10, 12.5 + r, 15), 127.5, 1e-9);
  const double r16 = SphereIsoRadius(kDims, ScalarType::kInt16, 0);
  EXPECT_NEAR(-32768 + 65535 * Unit(10, 12.5, 15 + r16), 0, 1e-9);
}

}  // namespace
}  // namespace voxstore
