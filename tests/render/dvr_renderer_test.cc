#include "render/dvr_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/block_source.h"
#include "render/gradient.h"
#include "tests/render/test_volumes.h"

namespace voxstore::render {
namespace {

constexpr size_t kUnlimited = size_t{1} << 40;
constexpr double kTolerance = 1.0 / 255;

// A float volume, its block files (b = 4 and 8) in memory, and an independent reference
// compositor that samples straight from the array.
class DvrScene {
 public:
  DvrScene(Dims dims, std::vector<float> values) : dims_(dims), values_(std::move(values)) {
    testing::ArrayVolumeSource<float> source(dims, values_);
    const int sizes[] = {4, 8};
    EXPECT_TRUE(BuildBlockDirectory(fs_.get(), "vol", &source, sizes).ok());
  }

  std::unique_ptr<PagedVolume> OpenValues(int b) {
    return std::make_unique<PagedVolume>(OpenBlockDirectory(fs_.get(), "vol", b).value(), kUnlimited);
  }
  DvrRenderResult Render(int b, const Camera& camera, const TransferFunction& tf, DvrRenderOptions options) {
    auto values = OpenValues(b);
    std::unique_ptr<PagedVolume> gradient;
    if (tf.uses_gradient()) gradient = OpenGradientVolume(values.get(), kUnlimited, 2).value();
    auto result = RenderVolumeDvr({values.get(), gradient.get()}, camera, tf, options);
    EXPECT_TRUE(result.ok()) << result.status().message();
    return std::move(result).value();
  }

  double At(int64_t x, int64_t y, int64_t z) const { return values_[x + dims_.x * (y + dims_.y * z)]; }
  // Central differences on the grid, one-sided at the border.
  double GradientMagnitude(int64_t x, int64_t y, int64_t z) const {
    const int64_t p[3] = {x, y, z}, n[3] = {dims_.x, dims_.y, dims_.z};
    double sum = 0;
    for (int a = 0; a < 3; ++a) {
      int64_t lo[3] = {x, y, z}, hi[3] = {x, y, z};
      lo[a] = std::max<int64_t>(p[a] - 1, 0);
      hi[a] = std::min<int64_t>(p[a] + 1, n[a] - 1);
      const double d = (At(hi[0], hi[1], hi[2]) - At(lo[0], lo[1], lo[2])) / double(hi[a] - lo[a]);
      sum += d * d;
    }
    return std::sqrt(sum);
  }
  // Trilinear interpolation of f(x, y, z) over the vertices.
  template <typename F>
  double Trilinear(const Vec3& p, F&& f) const {
    const int64_t n[3] = {dims_.x, dims_.y, dims_.z};
    int64_t c[3];
    double w[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = std::clamp<int64_t>(static_cast<int64_t>(std::floor(p[a])), 0, n[a] - 2);
      w[a] = std::clamp(p[a] - c[a], 0.0, 1.0);
    }
    double r = 0;
    for (int k = 0; k < 8; ++k) {
      r += f(c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + (k >> 2)) * ((k & 1) ? w[0] : 1 - w[0]) *
           ((k & 2) ? w[1] : 1 - w[1]) * ((k & 4) ? w[2] : 1 - w[2]);
    }
    return r;
  }

  // Reference: samples t = i·step inside the volume box, front-to-back, no acceleration.
  Image Reference(const Camera& camera, const TransferFunction& tf, double step) const {
    const CameraRays rays(camera);
    Image image(camera.width, camera.height);
    const double hi[3] = {double(dims_.x - 1), double(dims_.y - 1), double(dims_.z - 1)};
    for (int j = 0; j < camera.height; ++j)
      for (int i = 0; i < camera.width; ++i) {
        const Vec3 d = rays.Direction(i, j), e = camera.eye;
        double t0 = 0, t1 = 1e300;
        for (int a = 0; a < 3; ++a) {
          double ta = (0 - e[a]) / d[a], tb = (hi[a] - e[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        double rgb[3] = {0, 0, 0}, alpha = 0;
        for (int64_t s = static_cast<int64_t>(std::ceil(t0 / step)); s * step < t1; ++s) {
          const Vec3 p = e + d * (s * step);
          const double v = Trilinear(p, [&](int64_t x, int64_t y, int64_t z) { return At(x, y, z); });
          const double g = tf.uses_gradient()
                               ? Trilinear(p, [&](int64_t x, int64_t y, int64_t z) { return GradientMagnitude(x, y, z); })
                               : 0.0;
          const TfSample ts = tf.Evaluate(v, g);
          const double a = 1 - std::exp(-ts.opacity * step);
          const float c[3] = {ts.r, ts.g, ts.b};
          for (int ch = 0; ch < 3; ++ch) rgb[ch] += (1 - alpha) * a * c[ch];
          alpha += (1 - alpha) * a;
        }
        const size_t px = image.Index(i, j);
        for (int ch = 0; ch < 3; ++ch) image.rgba[4 * px + ch] = static_cast<float>(rgb[ch]);
        image.rgba[4 * px + 3] = static_cast<float>(alpha);
      }
    return image;
  }

 private:
  Dims dims_;
  std::vector<float> values_;
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
};

double MaxDifference(const Image& a, const Image& b) {
  double m = 0;
  for (size_t n = 0; n < a.rgba.size(); ++n) m = std::max(m, double(std::abs(a.rgba[n] - b.rgba[n])));
  return m;
}

double MeanDifference(const Image& a, const Image& b) {
  double s = 0;
  for (size_t n = 0; n < a.rgba.size(); ++n) s += std::abs(a.rgba[n] - b.rgba[n]);
  return s / double(a.rgba.size());
}

double Coverage(const Image& image) {
  int covered = 0;
  for (size_t p = 0; p < image.depth.size(); ++p) covered += image.rgba[4 * p + 3] > 0.01f ? 1 : 0;
  return double(covered) / double(image.depth.size());
}

Camera TestCamera(Dims d, double phi, double theta, int size) {
  return MakeViewCamera(ViewKind::kFar, phi, theta, d, size, size);
}

// A distance field around an off-centre point in a 37 × 33 × 29 volume (partial blocks for b = 4
// and 8): shells of a 1D transfer function leave empty space inside and outside.
const Dims kDims{37, 33, 29};
std::vector<float> ShellField() { return testing::SphereDistance(kDims, 17.3, 15.1, 13.7); }

TransferFunction ShellTf() {
  return TransferFunction::OneD({{5.0, {0.2f, 0.4f, 1.0f, 0.0f}},
                                 {6.0, {0.2f, 0.4f, 1.0f, 0.3f}},
                                 {7.0, {0.2f, 0.4f, 1.0f, 0.0f}},
                                 {10.0, {1.0f, 0.6f, 0.2f, 0.0f}},
                                 {11.0, {1.0f, 0.6f, 0.2f, 0.8f}},
                                 {12.0, {1.0f, 0.6f, 0.2f, 0.0f}}});
}

TransferFunction WidgetTf() {
  TfWidget box;
  box.kind = TfWidget::Kind::kBox;
  box.lo[0] = 8, box.hi[0] = 9.5, box.lo[1] = 0.9, box.hi[1] = 1.1;
  box.color[0] = 0.1f, box.color[1] = 0.9f, box.color[2] = 0.3f;
  box.opacity = 0.2f;
  TfWidget gauss;
  gauss.kind = TfWidget::Kind::kGaussian;
  gauss.center[0] = 12, gauss.center[1] = 1.0, gauss.width[0] = 0.7, gauss.width[1] = 0.5;
  gauss.color[0] = 1.0f, gauss.color[1] = 0.3f, gauss.color[2] = 0.1f;
  gauss.opacity = 0.9f;
  return TransferFunction::TwoD({box, gauss});
}

TEST(DvrRendererTest, ListsMatchBaselineForBlockSizesAndThreads) {
  DvrScene scene(kDims, ShellField());
  const Camera camera = TestCamera(kDims, 55, 20, 64);
  const TransferFunction tf = ShellTf();
  DvrRenderOptions options;
  options.ert = 1;
  options.k = 0;
  options.threads = 1;
  const DvrRenderResult baseline = scene.Render(8, camera, tf, options);
  EXPECT_GT(Coverage(baseline.image), 0.05);
  EXPECT_GT(baseline.stats.composition_steps, 0);
  for (int b : {4, 8}) {
    const int64_t composition = scene.Render(b, camera, tf, options).stats.composition_steps;
    for (int threads : {1, 2}) {
      for (int k : {0, 1, 3, 48}) {
        DvrRenderOptions o = options;
        o.k = k;
        o.threads = threads;
        const DvrRenderResult r = scene.Render(b, camera, tf, o);
        EXPECT_LE(MaxDifference(r.image, baseline.image), kTolerance)
            << "b=" << b << " threads=" << threads << " k=" << k;
        // The lists leap over the same transparent space: the same samples are composited.
        EXPECT_EQ(r.stats.composition_steps, composition) << "b=" << b << " threads=" << threads << " k=" << k;
      }
    }
  }
}

// The hybrid caster traces the rays of each 2 × 2 group together; at odd image sizes the last
// row and column of groups have pixels outside the image. Every model (point, pre-integrated,
// shaded, 2D) and early termination inside a group must give the baseline's rays.
TEST(DvrRendererTest, RayGroupsMatchBaselineAtOddImageSizes) {
  DvrScene scene(kDims, ShellField());
  const Camera camera = MakeViewCamera(ViewKind::kFar, 40, 65, kDims, 37, 29);
  struct Case {
    const char* name;
    TransferFunction tf;
    DvrRenderOptions options;
  };
  const std::vector<Case> cases = {
      {"point", ShellTf(), {.ert = 0.9}},
      {"preintegrated", ShellTf(), {.step = 0.9, .ert = 1, .preintegrate = true}},
      {"shaded", ShellTf(), {.ert = 0.95, .shading = true}},
      {"2d", WidgetTf(), {.ert = 0.9}}};
  for (const Case& c : cases) {
    for (int b : {4, 8}) {
      DvrRenderOptions o = c.options;
      o.k = 0;
      o.threads = 2;
      const DvrRenderResult baseline = scene.Render(b, camera, c.tf, o);
      EXPECT_GT(Coverage(baseline.image), 0.05) << c.name;
      o.k = 5;
      const DvrRenderResult hybrid = scene.Render(b, camera, c.tf, o);
      EXPECT_LE(MaxDifference(hybrid.image, baseline.image), kTolerance) << c.name << " b " << b;
      EXPECT_EQ(hybrid.stats.composition_steps, baseline.stats.composition_steps) << c.name << " b " << b;
      EXPECT_EQ(hybrid.stats.early_terminated, baseline.stats.early_terminated) << c.name << " b " << b;
    }
  }
}

TEST(DvrRendererTest, MatchesReferenceCompositor1D) {
  DvrScene scene(kDims, ShellField());
  const TransferFunction tf = ShellTf();
  for (double step : {0.5, 0.83}) {
    const Camera camera = TestCamera(kDims, 70, 115, 48);
    const Image reference = scene.Reference(camera, tf, step);
    EXPECT_GT(Coverage(reference), 0.05);
    for (int k : {0, 40}) {
      const DvrRenderResult r = scene.Render(4, camera, tf, {.step = step, .ert = 1, .k = k, .threads = 2});
      EXPECT_LE(MaxDifference(r.image, reference), kTolerance) << "step " << step << " k " << k;
    }
  }
}

TEST(DvrRendererTest, MatchesReferenceCompositor2D) {
  DvrScene scene(kDims, ShellField());
  const TransferFunction tf = WidgetTf();
  const Camera camera = TestCamera(kDims, 35, 200, 48);
  const Image reference = scene.Reference(camera, tf, 0.5);
  EXPECT_GT(Coverage(reference), 0.05);
  for (int b : {4, 8}) {
    for (int k : {0, 50}) {
      const DvrRenderResult r = scene.Render(b, camera, tf, {.ert = 1, .k = k, .threads = 2});
      EXPECT_LE(MaxDifference(r.image, reference), kTolerance) << "b " << b << " k " << k;
    }
  }
}

TEST(DvrRendererTest, EarlyTerminationStopsRaysAndKeepsTheImageClose) {
  DvrScene scene(kDims, ShellField());
  TransferFunction tf = TransferFunction::OneD({{0, {1, 1, 1, 3}}, {40, {1, 1, 1, 3}}});
  const Camera camera = TestCamera(kDims, 60, 30, 32);
  const DvrRenderResult full = scene.Render(8, camera, tf, {.ert = 1, .k = 40, .threads = 1});
  const DvrRenderResult early = scene.Render(8, camera, tf, {.ert = 0.99, .k = 40, .threads = 1});
  EXPECT_GT(early.stats.early_terminated, 0);
  EXPECT_LT(early.stats.composition_steps, full.stats.composition_steps);
  EXPECT_LE(MaxDifference(early.image, full.image), 0.011);
}

TEST(DvrRendererTest, TransparentTransferFunctionCompositesNothing) {
  DvrScene scene(kDims, ShellField());
  const TransferFunction tf = TransferFunction::OneD({{0, {1, 1, 1, 0}}, {100, {1, 0, 0, 0}}});
  const Camera camera = TestCamera(kDims, 45, 45, 32);
  for (int k : {0, 40}) {
    const DvrRenderResult r = scene.Render(4, camera, tf, {.k = k, .threads = 2});
    EXPECT_EQ(r.stats.composition_steps, 0) << "k " << k;
    for (float v : r.image.rgba) ASSERT_EQ(v, 0.0f);
    if (k > 0) {
      EXPECT_EQ(r.stats.rays, 0);  // every list is empty
    }
  }
}

TEST(DvrRendererTest, PreintegrationRemovesBandingOfAThinShell) {
  DvrScene scene(kDims, ShellField());
  // A shell 0.4 voxel thick (|∇f| = 1), sampled every 1.7 voxels.
  const TransferFunction tf = TransferFunction::OneD(
      {{9.8, {1, 1, 1, 0}}, {10.0, {1, 1, 1, 1.5}}, {10.2, {1, 1, 1, 0}}});
  const Camera camera = TestCamera(kDims, 50, 30, 48);
  const Image fine = scene.Render(8, camera, tf, {.step = 0.02, .ert = 1, .k = 40, .threads = 2}).image;
  const Image coarse = scene.Render(8, camera, tf, {.step = 1.7, .ert = 1, .k = 40, .threads = 2}).image;
  const Image pre =
      scene.Render(8, camera, tf, {.step = 1.7, .ert = 1, .k = 40, .threads = 2, .preintegrate = true}).image;
  const double without = MeanDifference(coarse, fine), with = MeanDifference(pre, fine);
  EXPECT_GT(Coverage(fine), 0.05);
  RecordProperty("mean_error_without", std::to_string(without));
  RecordProperty("mean_error_with", std::to_string(with));
  EXPECT_LT(with, 0.25 * without) << "with " << with << " without " << without;
}

TEST(DvrRendererTest, ShadingDarkensAndKeepsAlpha) {
  DvrScene scene(kDims, ShellField());
  const TransferFunction tf = ShellTf();
  const Camera camera = TestCamera(kDims, 50, 30, 32);
  const Image plain = scene.Render(4, camera, tf, {.ert = 1, .k = 40, .threads = 1}).image;
  const Image shaded = scene.Render(4, camera, tf, {.ert = 1, .k = 40, .threads = 1, .shading = true}).image;
  for (size_t p = 0; p < plain.depth.size(); ++p) {
    EXPECT_NEAR(plain.rgba[4 * p + 3], shaded.rgba[4 * p + 3], 1e-6);
    for (int c = 0; c < 3; ++c) EXPECT_LE(shaded.rgba[4 * p + c], plain.rgba[4 * p + c] + 1e-6);
  }
}

TEST(DvrRendererTest, RejectsBadOptions) {
  DvrScene scene(kDims, ShellField());
  auto values = scene.OpenValues(8);
  const Camera camera = TestCamera(kDims, 50, 30, 16);
  auto no_gradient = RenderVolumeDvr({values.get(), nullptr}, camera, WidgetTf(), {});
  ASSERT_FALSE(no_gradient.ok());
  EXPECT_NE(no_gradient.status().message().find("gradient"), std::string::npos);
  auto gradient = OpenGradientVolume(values.get(), kUnlimited, 1).value();
  auto pre2d = RenderVolumeDvr({values.get(), gradient.get()}, camera, WidgetTf(), {.preintegrate = true});
  ASSERT_FALSE(pre2d.ok());
  EXPECT_NE(pre2d.status().message().find("preintegrate"), std::string::npos);
  auto step = RenderVolumeDvr({values.get(), nullptr}, camera, ShellTf(), {.step = 0});
  ASSERT_FALSE(step.ok());
  EXPECT_NE(step.status().message().find("step"), std::string::npos);
}

}  // namespace
}  // namespace voxstore::render
