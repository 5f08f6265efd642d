#include "render/transfer_function_step_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace voxstore::render {
namespace {

double Alpha(double opacity, double step) { return -std::expm1(-opacity * step); }

std::vector<double> Channels(const TfSample& s, double step) { return {s.r, s.g, s.b, Alpha(s.opacity, step)}; }

std::vector<double> Channels(const Float4& e) { return {e[0], e[1], e[2], e[3]}; }

// Against the exact function, at steps and bends too: colour within rounding, α within
// Δσ²·Δt²/8 (Δσ: the opacity change over the value's table bin); constant beyond the ends.
TEST(DvrStepSampleTableTest, MatchesTheExactPointModel) {
  const std::vector<std::vector<TfPoint>> functions = {
      {{10, {0, 0, 0, 0}}, {20, {1, 0.5f, 0, 2}}, {20, {0, 1, 0, 1}}, {30, {0, 0, 1, 3}}},
      {{10, {0, 0, 0, 0}}, {10, {1, 1, 0, 4}}, {12.3, {0, 1, 1, 0.5f}}, {30, {1, 0, 1, 0}}, {30, {0, 0, 1, 2}}}};
  for (const std::vector<TfPoint>& points : functions) {
    const TransferFunction tf = TransferFunction::OneD(points);
    const double first = 10, h = 20.0 / StepSampleTable::kEntries;
    for (const float step : {0.25f, 0.5f, 2.0f}) {
      const StepSampleTable table(tf, step);
      for (int n = 0; n <= 200000; ++n) {
        const float v = static_cast<float>(5 + 30.0 * n / 200000);  // also beyond both ends
        const std::vector<double> got = Channels(table(v)), exact = Channels(tf.Evaluate1D(v), step);
        const double lo = first + std::clamp(std::floor((v - first) / h), 0.0, double{StepSampleTable::kEntries}) * h;
        const double ds = std::abs(tf.Evaluate1D(lo + h).opacity - tf.Evaluate1D(lo).opacity) * step;
        for (int ch = 0; ch < 4; ++ch) {
          const double bound = (ch == 3 ? ds * ds / 8 : 0) + 1e-6;
          ASSERT_LE(std::abs(got[ch] - exact[ch]), bound) << "v " << v << " channel " << ch << " step " << step;
        }
      }
    }
  }
}

TEST(DvrStepSampleTableTest, TransparentValuesGiveZeroAlpha) {
  const TransferFunction tf =
      TransferFunction::OneD({{0, {1, 1, 1, 0}}, {100, {1, 1, 1, 0}}, {200, {1, 1, 1, 1}}});
  const StepSampleTable table(tf, 0.5f);
  const double h = 200.0 / StepSampleTable::kEntries;
  for (double v = -50; v < 100 - h; v += 0.01) EXPECT_EQ(table(static_cast<float>(v))[3], 0) << "v " << v;
  EXPECT_GT(table(150)[3], 0);
}

TEST(DvrStepSampleTableTest, SinglePointIsConstant) {
  const TransferFunction tf = TransferFunction::OneD({{7, {0.25f, 0.5f, 0.75f, 1}}});
  const StepSampleTable table(tf, 0.5f);
  for (const float v : {-100.f, 7.f, 1e6f}) {
    const Float4 e = table(v);
    EXPECT_FLOAT_EQ(e[0], 0.25f);
    EXPECT_FLOAT_EQ(e[1], 0.5f);
    EXPECT_FLOAT_EQ(e[2], 0.75f);
    EXPECT_FLOAT_EQ(e[3], static_cast<float>(Alpha(1, 0.5)));
  }
}

}  // namespace
}  // namespace voxstore::render
