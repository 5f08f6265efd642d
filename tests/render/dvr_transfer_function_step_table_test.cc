#include "render/transfer_function_step_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace voxstore::render {
namespace {

double Alpha(double opacity, double step) { return -std::expm1(-opacity * step); }

std::vector<double> Channels(const TfSample& s, double step) { return {s.r, s.g, s.b, Alpha(s.opacity, step)}; }

std::vector<double> Channels(const StepSampleTable::Entry& e) { return {e.r, e.g, e.b, e.alpha}; }

// Against the exact function: within rounding (α: Δσ²·Δt²/8) in bins inside one segment, within
// the function's change over the bin in bins that hold a control point; constant beyond the ends.
TEST(DvrStepSampleTableTest, MatchesTheExactPointModel) {
  const TransferFunction tf = TransferFunction::OneD(
      {{10, {0, 0, 0, 0}}, {20, {1, 0.5f, 0, 2}}, {20, {0, 1, 0, 1}}, {30, {0, 0, 1, 3}}});
  const double first = 10, h = 20.0 / StepSampleTable::kEntries;
  for (const float step : {0.25f, 0.5f, 2.0f}) {
    const StepSampleTable table(tf, step);
    for (int n = 0; n <= 200000; ++n) {
      const double v = 5 + 30.0 * n / 200000;  // also beyond both ends
      const std::vector<double> got = Channels(table(v)), exact = Channels(tf.Evaluate1D(v), step);
      const double k = std::clamp(std::floor((v - first) / h), 0.0, double{StepSampleTable::kEntries});
      const double lo = first + k * h, hi = lo + h;
      const bool kink = (lo <= 20 && 20 <= hi) || lo <= first || hi >= 30;
      // The function's change over the bin: its values at the bin's ends, the kink and v.
      const std::vector<double> at_lo = Channels(tf.Evaluate1D(lo), step);
      std::vector<double> change(4, 0);
      for (const double x : {hi, 20.0, v}) {
        const std::vector<double> c = Channels(tf.Evaluate1D(std::clamp(x, lo, hi)), step);
        for (int ch = 0; ch < 4; ++ch) change[ch] = std::max(change[ch], std::abs(c[ch] - at_lo[ch]));
      }
      for (int ch = 0; ch < 4; ++ch) {
        const double ds = std::abs(tf.Evaluate1D(hi).opacity - tf.Evaluate1D(lo).opacity) * step;
        const double bound = kink ? 2 * change[ch] + 1e-6 : (ch == 3 ? ds * ds / 8 : 0) + 1e-6;
        ASSERT_LE(std::abs(got[ch] - exact[ch]), bound) << "v " << v << " channel " << ch << " step " << step;
      }
    }
  }
}

TEST(DvrStepSampleTableTest, TransparentValuesGiveZeroAlpha) {
  const TransferFunction tf =
      TransferFunction::OneD({{0, {1, 1, 1, 0}}, {100, {1, 1, 1, 0}}, {200, {1, 1, 1, 1}}});
  const StepSampleTable table(tf, 0.5f);
  const double h = 200.0 / StepSampleTable::kEntries;
  for (double v = -50; v < 100 - h; v += 0.01) EXPECT_EQ(table(v).alpha, 0) << "v " << v;
  EXPECT_GT(table(150).alpha, 0);
}

TEST(DvrStepSampleTableTest, SinglePointIsConstant) {
  const TransferFunction tf = TransferFunction::OneD({{7, {0.25f, 0.5f, 0.75f, 1}}});
  const StepSampleTable table(tf, 0.5f);
  for (const double v : {-100.0, 7.0, 1e6}) {
    const StepSampleTable::Entry e = table(v);
    EXPECT_FLOAT_EQ(e.r, 0.25f);
    EXPECT_FLOAT_EQ(e.g, 0.5f);
    EXPECT_FLOAT_EQ(e.b, 0.75f);
    EXPECT_FLOAT_EQ(e.alpha, static_cast<float>(Alpha(1, 0.5)));
  }
}

}  // namespace
}  // namespace voxstore::render
