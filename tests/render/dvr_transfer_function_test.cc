#include "render/transfer_function.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "render/transfer_function_preintegration.h"

namespace voxstore::render {
namespace {

TEST(DvrTransferFunctionTest, OneDIsPiecewiseLinearAndConstantBeyondTheEnds) {
  auto tf = ParseTransferFunctionJson(R"({"type":"1d","points":[[10,0,0,0,0],[20,1,0.5,0,2],[20,0,1,0,1],[30,0,0,1,3]]})",
                                      "tf.json");
  ASSERT_TRUE(tf.ok()) << tf.status().message();
  EXPECT_FALSE(tf->uses_gradient());
  EXPECT_FLOAT_EQ(tf->Evaluate(0, 0).opacity, 0);
  EXPECT_FLOAT_EQ(tf->Evaluate(15, 99).opacity, 1);
  EXPECT_FLOAT_EQ(tf->Evaluate(15, 0).r, 0.5f);
  EXPECT_FLOAT_EQ(tf->Evaluate(25, 0).opacity, 2);  // after the step at 20
  EXPECT_FLOAT_EQ(tf->Evaluate(25, 0).g, 0.5f);
  EXPECT_FLOAT_EQ(tf->Evaluate(99, 0).opacity, 3);
  EXPECT_FLOAT_EQ(tf->Evaluate(99, 0).b, 1);
}

// The definition of the 1D function, by a linear search over the points.
TfSample LinearSearchEvaluate(const std::vector<TfPoint>& p, double v) {
  if (v <= p.front().value) return p.front().sample;
  if (v >= p.back().value) return p.back().sample;
  size_t hi = 1;
  while (!(v < p[hi].value)) ++hi;
  const double w = (v - p[hi - 1].value) / (p[hi].value - p[hi - 1].value);
  auto mix = [w](float x, float y) { return static_cast<float>(x + (y - x) * w); };
  const TfSample& a = p[hi - 1].sample;
  const TfSample& b = p[hi].sample;
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), mix(a.opacity, b.opacity)};
}

TEST(DvrTransferFunctionTest, OneDBinLookUpEqualsLinearSearch) {
  // Uneven spacing, a step (equal values), a triple point, a segment far narrower than a bin and
  // points on bin boundaries of the 1024 bins over [0, 4096].
  const std::vector<TfPoint> points = {
      {0, {0, 0, 0, 0}},          {4, {0.1f, 0.2f, 0.3f, 0.05f}}, {1150, {0.9f, 0.8f, 0.65f, 0}},
      {1150.001, {1, 0, 0, 2}},   {1400, {0.95f, 0.9f, 0.8f, 0.25f}}, {1400, {0, 1, 0, 3}},
      {1400, {0, 0, 1, 0.5f}},    {2200, {1, 1, 0.95f, 0.6f}},     {4095, {1, 1, 1, 0.8f}},
      {4096, {0, 0, 0, 0}}};
  const TransferFunction tf = TransferFunction::OneD(points);
  std::vector<double> values = {-1, 0, 4, 3.999999, 4.000001, 1150, 1150.0005, 1150.001, 1400, 1399.9999999,
                                1400.0000001, 4095, 4095.5, 4096, 5000};
  for (int bin = 0; bin <= 1024; ++bin) {
    const double start = 4096.0 * bin / 1024;
    values.insert(values.end(), {start, std::nextafter(start, -1.0), std::nextafter(start, 1e9)});
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> any(-10, 4110);
  for (int n = 0; n < 100000; ++n) values.push_back(any(rng));
  for (const double v : values) {
    const TfSample want = LinearSearchEvaluate(points, v), got = tf.Evaluate(v, 0);
    ASSERT_EQ(got.r, want.r) << v;
    ASSERT_EQ(got.g, want.g) << v;
    ASSERT_EQ(got.b, want.b) << v;
    ASSERT_EQ(got.opacity, want.opacity) << v;
    const TfSample fast = tf.Evaluate1D(v);  // the sampler's float path
    ASSERT_NEAR(fast.r, want.r, 1e-6) << v;
    ASSERT_NEAR(fast.g, want.g, 1e-6) << v;
    ASSERT_NEAR(fast.b, want.b, 1e-6) << v;
    ASSERT_NEAR(fast.opacity, want.opacity, 1e-6) << v;
  }
  EXPECT_EQ(tf.Evaluate(1400, 0).opacity, 0.5f);  // the last of equal points rules at the step
  const TransferFunction single = TransferFunction::OneD({{3, {1, 1, 1, 2}}});  // one point: constant
  EXPECT_EQ(single.Evaluate(7, 0).opacity, 2);
  EXPECT_EQ(single.Evaluate1D(-7).opacity, 2);
}

TEST(DvrTransferFunctionTest, StepAlphaTableIsOneMinusExp) {
  for (const float peak : {0.004f, 0.8f, 3.0f, 50.0f}) {
    for (const float step : {0.1f, 0.5f, 1.0f, 2.0f}) {
      const StepAlphaTable table(peak, step);
      double worst = 0;
      for (int n = 0; n <= 100000; ++n) {
        const float opacity = peak * static_cast<float>(n) / 100000 * 1.25f;  // also beyond the peak
        const double exact = -std::expm1(-static_cast<double>(opacity) * static_cast<double>(step));
        worst = std::max(worst, std::abs(table(opacity) - exact));
      }
      const double h = peak / StepAlphaTable::kEntries * step;  // the bound of the header
      EXPECT_LT(worst, h * h / 8 + 1e-7) << "peak " << peak << " step " << step;
      EXPECT_EQ(table(0), 0);
    }
  }
  EXPECT_EQ(StepAlphaTable(0, 0.5f)(0), 0);
}

TEST(DvrTransferFunctionTest, TwoDWidgetsTakeMaxOpacityAndWeightedColour) {
  auto tf = ParseTransferFunctionJson(R"({"type":"2d","widgets":[
      {"kind":"box","value":[0,10],"gradient":[0,5],"color":[1,0,0],"opacity":0.5},
      {"kind":"gaussian","center":[10,5],"width":[2,1],"color":[0,0,1],"opacity":1.5}]})",
                                      "tf.json");
  ASSERT_TRUE(tf.ok()) << tf.status().message();
  EXPECT_TRUE(tf->uses_gradient());
  const TfSample inside = tf->Evaluate(2, 1);  // box only (Gaussian at r^2 = 16 + 16 is cut off)
  EXPECT_FLOAT_EQ(inside.opacity, 0.5f);
  EXPECT_FLOAT_EQ(inside.r, 1);
  const TfSample both = tf->Evaluate(10, 5);  // box edge and Gaussian centre
  EXPECT_FLOAT_EQ(both.opacity, 1.5f);
  EXPECT_NEAR(both.r, 0.5 / 2.0, 1e-6);
  EXPECT_NEAR(both.b, 1.5 / 2.0, 1e-6);
  EXPECT_FLOAT_EQ(tf->Evaluate(10 + 2 * 3.01, 5).opacity, 0);  // beyond 3 sigma: exactly 0
  EXPECT_FLOAT_EQ(tf->Evaluate(50, 50).r, 0);
  const TfSample gauss = tf->Evaluate(11, 5);  // r^2 = 0.25
  const double cut = std::exp(-4.5);
  EXPECT_NEAR(gauss.opacity, 1.5 * (std::exp(-0.125) - cut) / (1 - cut), 1e-6);
}

// The rectangle bounds hold against dense sampling.
TEST(DvrTransferFunctionTest, RectangleBoundsEncloseSampledOpacities) {
  auto tf = ParseTransferFunctionJson(R"({"type":"2d","widgets":[
      {"kind":"box","value":[3,7],"gradient":[1,2],"color":[1,0,0],"opacity":0.5},
      {"kind":"gaussian","center":[10,5],"width":[2,1],"color":[0,0,1],"opacity":1.5}]})",
                                      "tf.json")
                .value();
  for (double v0 = 0; v0 < 16; v0 += 1.3)
    for (double g0 = 0; g0 < 9; g0 += 0.9) {
      const double v1 = v0 + 1.7, g1 = g0 + 0.6;
      const double hi = tf.MaxOpacity(v0, v1, g0, g1), lo = tf.MinOpacityBound(v0, v1, g0, g1);
      double seen_max = 0, seen_min = 1e9;
      for (int a = 0; a <= 20; ++a)
        for (int b = 0; b <= 20; ++b) {
          const double o = tf.Evaluate(v0 + (v1 - v0) * a / 20, g0 + (g1 - g0) * b / 20).opacity;
          seen_max = std::max(seen_max, o);
          seen_min = std::min(seen_min, o);
        }
      EXPECT_GE(hi + 1e-6, seen_max);
      EXPECT_LE(lo - 1e-6, seen_min);
      EXPECT_NEAR(hi, seen_max, 0.05);  // exact up to the sampling grid
    }
}

TEST(DvrTransferFunctionTest, MalformedFilesNameTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"{", "tf.json: not valid JSON"},
      {R"({"points":[]})", "tf.json: type: expected \"1d\" or \"2d\" (missing)"},
      {R"({"type":"3d"})", "tf.json: type: expected \"1d\" or \"2d\""},
      {R"({"type":"1d"})", "tf.json: points: expected a value (missing)"},
      {R"({"type":"1d","points":[[0,0,0,0,0],[1,2,3]]})", "tf.json: points[1]: expected 5 numbers"},
      {R"({"type":"1d","points":[[5,0,0,0,0],[1,0,0,0,0]]})", "tf.json: points[1][0]: expected values in"},
      {R"({"type":"1d","points":[[0,0,1.5,0,0]]})", "tf.json: points[0]: expected [value, r, g, b, opacity]"},
      {R"({"type":"2d","widgets":[]})", "tf.json: widgets: expected a non-empty array"},
      {R"({"type":"2d","widgets":[{"kind":"box","value":[0,1],"color":[1,1,1],"opacity":1},
          {"kind":"box","value":[0,1],"color":[1,1,1],"opacity":1},
          {"kind":"gaussian","center":[1],"width":[1,1],"color":[1,1,1],"opacity":1}]})",
       "tf.json: widgets[2].center: expected 2 numbers"},
      {R"({"type":"2d","widgets":[{"kind":"cone","color":[1,1,1],"opacity":1}]})",
       "tf.json: widgets[0].kind: expected \"box\" or \"gaussian\""},
      {R"({"type":"2d","widgets":[{"kind":"box","value":[0,1],"color":[1,1],"opacity":1}]})",
       "tf.json: widgets[0].color: expected 3 numbers"},
      {R"({"type":"2d","widgets":[{"kind":"box","value":[0,1],"color":[1,1,1],"opacity":-1}]})",
       "tf.json: widgets[0].opacity: expected a number >= 0"},
      {R"({"type":"2d","widgets":[{"kind":"gaussian","center":[0,0],"width":[0,1],"color":[1,1,1],"opacity":1}]})",
       "tf.json: widgets[0].width: expected 2 numbers > 0"},
      {R"({"type":"2d","widgets":[{"kind":"box","color":[1,1,1],"opacity":1}]})",
       "tf.json: widgets[0].value: expected a value (missing)"},
  };
  for (const auto& [json, message] : cases) {
    auto tf = ParseTransferFunctionJson(json, "tf.json");
    ASSERT_FALSE(tf.ok()) << json;
    EXPECT_EQ(tf.status().message().rfind(message, 0), 0u) << tf.status().message();
    EXPECT_EQ(tf.status().message().find('\n'), std::string::npos);
  }
}

TEST(DvrTransferFunctionTest, PresetsParse) {
  for (const std::string& name : TransferFunctionPresetNames()) {
    auto tf = PresetTransferFunction(name, 1024);
    EXPECT_TRUE(tf.ok()) << name << ": " << tf.status().message();
  }
  EXPECT_EQ(TransferFunctionPresetNames().size(), 3u);
  auto unknown = PresetTransferFunction("nope", 0);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("ct-bone"), std::string::npos);
}

TEST(DvrTransferFunctionTest, PreintegrationIntegratesOverValues) {
  // Opacity 1 on [10, 12], 0 elsewhere: a segment from 0 to 20 crosses 2 value units out of 20.
  const TransferFunction tf =
      TransferFunction::OneD({{9.999, {1, 0, 0, 0}}, {10, {1, 0, 0, 1}}, {12, {1, 0, 0, 1}}, {12.001, {1, 0, 0, 0}}});
  const PreintegratedTransferFunction pre(tf, 0, 20, 20001);
  float rgb[3];
  double alpha;
  pre.Segment(0, 20, 2.0, rgb, &alpha);
  EXPECT_NEAR(alpha, 1 - std::exp(-2.0 * 2.0 / 20.0), 1e-3);
  EXPECT_NEAR(rgb[0], 1.0, 1e-6);
  pre.Segment(11, 11, 0.5, rgb, &alpha);  // a constant segment is the point model
  EXPECT_NEAR(alpha, 1 - std::exp(-0.5), 1e-9);
  pre.Segment(20, 0, 2.0, rgb, &alpha);  // direction does not matter
  EXPECT_NEAR(alpha, 1 - std::exp(-2.0 * 2.0 / 20.0), 1e-3);
}

}  // namespace
}  // namespace voxstore::render
