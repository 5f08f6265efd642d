#include "render/block_discrimination.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace voxstore::render {
namespace {

TransferFunction Widgets() {
  TfWidget box;
  box.kind = TfWidget::Kind::kBox;
  box.lo[0] = 40, box.hi[0] = 60, box.lo[1] = 10, box.hi[1] = 30;
  box.opacity = 0.4f;
  TfWidget gauss;
  gauss.kind = TfWidget::Kind::kGaussian;
  gauss.center[0] = 150, gauss.center[1] = 50, gauss.width[0] = 10, gauss.width[1] = 8;
  gauss.opacity = 1.0f;
  return TransferFunction::TwoD({box, gauss});
}

// Brute force: the class of a rectangle from dense samples of the opacity.
void CheckAgainstSamples(const TransferFunction& tf, const BlockDiscrimination& d, double epsilon,
                         index::ValueRange v, index::ValueRange g) {
  const BlockClass cls = d.Classify(v, g);
  bool any = false, all = true;
  for (int a = 0; a <= 24; ++a)
    for (int b = 0; b <= 24; ++b) {
      const double o = tf.Evaluate(v.vmin + (v.vmax - v.vmin) * a / 24.0, g.vmin + (g.vmax - g.vmin) * b / 24.0).opacity;
      any |= o > epsilon;
      all &= o > epsilon;
    }
  if (any) {
    EXPECT_NE(cls, BlockClass::kTransparent) << v.vmin << ".." << v.vmax << " x " << g.vmin << ".." << g.vmax;
  }
  if (cls == BlockClass::kDiffuse) {
    EXPECT_TRUE(all) << v.vmin << ".." << v.vmax << " x " << g.vmin << ".." << g.vmax;
  }
}

TEST(DvrBlockDiscriminationTest, TransparentAndDiffuseAreExact) {
  const TransferFunction tf = Widgets();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(0, 255), grad(0, 100), len(0, 40);
  for (double epsilon : {0.0, 0.05}) {
    const BlockDiscrimination d(tf, {0, 255}, {0, 100}, epsilon);
    for (int n = 0; n < 3000; ++n) {
      const float v0 = value(rng), g0 = grad(rng);
      CheckAgainstSamples(tf, d, epsilon, {v0, std::min(255.0f, v0 + len(rng))}, {g0, std::min(100.0f, g0 + len(rng))});
    }
  }
}

TEST(DvrBlockDiscriminationTest, ClassifiesKnownRanges) {
  const BlockDiscrimination d(Widgets(), {0, 255}, {0, 100}, 0);
  EXPECT_EQ(d.Classify({0, 20}, {0, 100}), BlockClass::kTransparent);
  EXPECT_EQ(d.Classify({45, 55}, {15, 25}), BlockClass::kDiffuse);
  EXPECT_EQ(d.Classify({45, 55}, {0, 25}), BlockClass::kSemiTransparent);
  EXPECT_EQ(d.Classify({70, 100}, {0, 100}), BlockClass::kTransparent);
  EXPECT_EQ(d.Classify({145, 155}, {45, 55}), BlockClass::kDiffuse);
  EXPECT_EQ(d.Classify({}, {}), BlockClass::kTransparent);  // empty (beyond the volume)
}

TEST(DvrBlockDiscriminationTest, OneDIgnoresGradients) {
  const TransferFunction tf = TransferFunction::OneD({{100, {1, 1, 1, 0}}, {110, {1, 1, 1, 1}}, {120, {1, 1, 1, 0}}});
  const BlockDiscrimination d(tf, {0, 255}, {}, 0);
  EXPECT_EQ(d.gradient_bins(), 1);
  EXPECT_EQ(d.Classify({0, 99}, {}), BlockClass::kTransparent);
  EXPECT_EQ(d.Classify({121, 255}, {}), BlockClass::kTransparent);
  EXPECT_EQ(d.Classify({105, 115}, {}), BlockClass::kDiffuse);
  EXPECT_EQ(d.Classify({90, 105}, {}), BlockClass::kSemiTransparent);
  // A range touching the ramp's zero end exactly stays transparent; one bin beyond is not.
  EXPECT_NE(d.Classify({0, 101}, {}), BlockClass::kTransparent);
}

TEST(DvrBlockDiscriminationTest, AllVisibleRangesHaveNoTransparentSubrange) {
  const TransferFunction tf = Widgets();
  const BlockDiscrimination d(tf, {0, 255}, {0, 100}, 0);
  EXPECT_TRUE(d.AllVisible({45, 55}, {15, 25}));
  EXPECT_FALSE(d.AllVisible({45, 55}, {0, 25}));  // gradients below the box are transparent
  EXPECT_FALSE(d.AllVisible({}, {}));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> value(0, 255), grad(0, 100), len(0, 30), unit(0, 1);
  int all_visible = 0;
  for (int n = 0; n < 20000; ++n) {
    const float v0 = value(rng), g0 = grad(rng);
    const index::ValueRange v{v0, std::min(255.0f, v0 + len(rng))}, g{g0, std::min(100.0f, g0 + len(rng))};
    if (!d.AllVisible(v, g)) continue;
    ++all_visible;
    for (int s = 0; s < 20; ++s) {
      const float a = v.vmin + (v.vmax - v.vmin) * unit(rng), b = g.vmin + (g.vmax - g.vmin) * unit(rng);
      const index::ValueRange sv{a, a + (v.vmax - a) * unit(rng)}, sg{b, b + (g.vmax - b) * unit(rng)};
      EXPECT_NE(d.Classify(sv, sg), BlockClass::kTransparent) << sv.vmin << ".." << sv.vmax << " x " << sg.vmin;
    }
  }
  EXPECT_GT(all_visible, 0);
  // A 1D function that is nowhere zero: every range is all visible, gradients ignored.
  const TransferFunction band = TransferFunction::OneD({{0, {1, 1, 1, 0.1f}}, {255, {1, 1, 1, 0.2f}}});
  const BlockDiscrimination d1(band, {0, 255}, {}, 0);
  EXPECT_TRUE(d1.AllVisible({0, 255}, {}));
  EXPECT_TRUE(d1.NonEmpty({3, 3}, {}));
  EXPECT_FALSE(d1.NonEmpty({}, {}));
}

TEST(DvrBlockDiscriminationTest, ConstantDomain) {
  const TransferFunction tf = TransferFunction::OneD({{0, {1, 1, 1, 1}}});
  const BlockDiscrimination d(tf, {7, 7}, {}, 0);
  EXPECT_EQ(d.value_bins(), 1);
  EXPECT_EQ(d.Classify({7, 7}, {}), BlockClass::kDiffuse);
}

}  // namespace
}  // namespace voxstore::render
