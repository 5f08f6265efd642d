// The "noise" kind: seeded white noise over the type range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "storage/procedural/procedural_source.h"
#include "tests/storage/procedural/procedural_test_util.h"

namespace voxstore {
namespace {

using testing::ReadAll;
using testing::Spec;

TEST(NoiseSourceTest, Uint8IsRoughlyUniformOverTheRange) {
  const std::vector<uint8_t> v = ReadAll<uint8_t>(Spec("noise", {64, 64, 64}));
  std::vector<int64_t> histogram(256, 0);
  for (uint8_t x : v) ++histogram[x];
  const double expected = static_cast<double>(v.size()) / 255;  // the end values come up half as often
  double chi_square = 0;
  for (int i = 0; i < 256; ++i) {
    const double e = i == 0 || i == 255 ? expected / 2 : expected;
    chi_square += (histogram[i] - e) * (histogram[i] - e) / e;
  }
  // 255 degrees of freedom: mean 255, standard deviation about 22.6.
  EXPECT_LT(chi_square, 400);
  EXPECT_GT(chi_square, 150);
}

TEST(NoiseSourceTest, Int16ReachesBothEndsOfItsRange) {
  const std::vector<int16_t> v = ReadAll<int16_t>(Spec("noise", {64, 64, 64}, ScalarType::kInt16));
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  EXPECT_LT(*lo, -32000);
  EXPECT_GT(*hi, 32000);
}

TEST(NoiseSourceTest, NeighboursAreUncorrelated) {
  const std::vector<float> v = ReadAll<float>(Spec("noise", {64, 64, 64}, ScalarType::kFloat32));
  double sum = 0, sum_sq = 0, sum_next = 0;
  for (size_t i = 0; i + 1 < v.size(); ++i) {
    const double a = v[i] - 0.5, b = v[i + 1] - 0.5;
    sum += a;
    sum_sq += a * a;
    sum_next += a * b;
  }
  const double n = static_cast<double>(v.size() - 1);
  EXPECT_NEAR(sum / n, 0, 0.01);
  EXPECT_NEAR(sum_sq / n, 1.0 / 12, 0.002);  // variance of U(0, 1)
  EXPECT_NEAR(sum_next / sum_sq, 0, 0.01);   // lag-1 autocorrelation
}

TEST(NoiseSourceTest, TimestepsDrawFreshValues) {
  EXPECT_NE(ReadAll<uint8_t>(Spec("noise", {16, 16, 16}, ScalarType::kUint8, 1, 0)),
            ReadAll<uint8_t>(Spec("noise", {16, 16, 16}, ScalarType::kUint8, 1, 1)));
}

}  // namespace
}  // namespace voxstore
