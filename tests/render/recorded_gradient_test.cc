// The gradient ranges recorded at ingest, as the DVR path takes them (render/gradient.h,
// BlockSource::RecordedGradientRanges): for blocks paged from the bricks they equal the ranges a
// pass over every gradient block finds (b = m, and b > m through the union of metacells), blocks
// smaller than the metacells fall back to that pass, and a 2D transfer function renders the same
// pixels with either.
#include "render/gradient.h"

#include <gtest/gtest.h>

#include <cmath>

#include "index/step/step_metacells.h"
#include "index/step/time_step_ingest.h"
#include "render/brick_block_source.h"
#include "render/camera.h"
#include "render/dvr_renderer.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::render {
namespace {

constexpr size_t kUnlimited = size_t{1} << 40;

// Values around 4..16 with gradient magnitudes around 1, a constant slab at z < 6.
testing::MemoryVolumeSource Field(Dims d) {
  std::vector<uint8_t> v;
  for (int64_t z = 0; z < d.z; ++z)
    for (int64_t y = 0; y < d.y; ++y)
      for (int64_t x = 0; x < d.x; ++x) {
        v.push_back(z < 6 ? 3 : static_cast<uint8_t>(std::lround(10 + 6 * std::sin(x * 0.25) * std::cos(y * 0.2) + 0.1 * z)));
      }
  return testing::MemoryVolumeSource::FromSamples(VolumeInfo{d, ScalarType::kUint8}, v);
}

TransferFunction TwoDTf() {
  TfWidget box;
  box.kind = TfWidget::Kind::kBox;
  box.lo[0] = 8, box.hi[0] = 9.5, box.lo[1] = 0.5, box.hi[1] = 1.5;
  box.color[0] = 0.1f, box.color[1] = 0.9f, box.color[2] = 0.3f;
  box.opacity = 0.2f;
  TfWidget gauss;
  gauss.kind = TfWidget::Kind::kGaussian;
  gauss.center[0] = 13, gauss.center[1] = 1.2, gauss.width[0] = 1.5, gauss.width[1] = 0.8;
  gauss.color[0] = 1.0f, gauss.color[1] = 0.3f, gauss.color[2] = 0.1f;
  gauss.opacity = 0.6f;
  return TransferFunction::TwoD({box, gauss});
}

class RecordedGradientTest : public ::testing::Test {
 protected:
  std::shared_ptr<const index::StepMetacells> Ingest(int m) {
    testing::MemoryVolumeSource volume = Field(kDims);
    IngestOptions options;
    options.metacell_size = m;
    std::string store = "s";
    store += std::to_string(m);
    EXPECT_TRUE(index::IngestTimeStep(fs_.get(), store, 0, &volume, options, nullptr).ok());
    auto step = index::OpenStepMetacells(fs_.get(), store, 0);
    EXPECT_TRUE(step.ok()) << step.status().message();
    return std::move(step).value();
  }
  static constexpr Dims kDims{45, 38, 33};
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
};

TEST_F(RecordedGradientTest, RangesEqualThePassOverEveryBlock) {
  // Blocks are 4³ or 8³ (the renderers' sizes; BlockOctree holds no more); m = 16 stores are covered
  // by gradient_ranges_test.
  for (const auto& [m, b] : {std::pair{8, 8}, std::pair{4, 8}, std::pair{4, 4}}) {
    PagedVolume values(NewBrickBlockSource(Ingest(m), b), kUnlimited);
    ASSERT_TRUE(values.source().RecordedGradientRanges().has_value()) << "m " << m << " b " << b;
    auto recorded = NewGradientMagnitudeSource(&values, 2);
    auto pass = NewGradientMagnitudeSourceByPass(&values, 2);
    ASSERT_TRUE(recorded.ok() && pass.ok());
    for (uint32_t id = 0; id < values.grid().total(); ++id) {
      ASSERT_EQ((*recorded)->range(id), (*pass)->range(id)) << "m " << m << " b " << b << " block " << id;
    }
  }
}

TEST_F(RecordedGradientTest, BlocksSmallerThanMetacellsComputeTheirRanges) {
  PagedVolume values(NewBrickBlockSource(Ingest(8), 4), kUnlimited);
  EXPECT_FALSE(values.source().RecordedGradientRanges().has_value());
  auto opened = OpenGradientVolume(&values, kUnlimited, 2);
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  auto pass = NewGradientMagnitudeSourceByPass(&values, 2);
  ASSERT_TRUE(pass.ok());
  for (uint32_t id = 0; id < values.grid().total(); ++id) ASSERT_EQ((*opened)->source().range(id), (*pass)->range(id));
}

TEST_F(RecordedGradientTest, TwoDTransferFunctionRendersTheSamePixels) {
  const TransferFunction tf = TwoDTf();
  ASSERT_TRUE(tf.uses_gradient());
  auto step = Ingest(8);
  for (ViewKind view : {ViewKind::kFar, ViewKind::kClose}) {
    const Camera camera = MakeViewCamera(view, 35, 25, kDims, 48, 40);
    auto render = [&](bool recorded) {
      PagedVolume values(NewBrickBlockSource(step, 8), kUnlimited);
      auto source = recorded ? NewGradientMagnitudeSource(&values, 2) : NewGradientMagnitudeSourceByPass(&values, 2);
      EXPECT_TRUE(source.ok());
      PagedVolume gradient(std::move(source).value(), kUnlimited);
      DvrRenderOptions options;
      options.threads = 2;
      auto result = RenderVolumeDvr({&values, &gradient}, camera, tf, options);
      EXPECT_TRUE(result.ok()) << result.status().message();
      return std::move(result).value();
    };
    const DvrRenderResult with_pass = render(false), with_recorded = render(true);
    double alpha = 0;
    for (size_t i = 3; i < with_pass.image.rgba.size(); i += 4) alpha += with_pass.image.rgba[i];
    EXPECT_GT(alpha, 1.0) << "the transfer function shows something";
    EXPECT_EQ(with_recorded.image.rgba, with_pass.image.rgba);
    EXPECT_EQ(with_recorded.stats.composition_steps, with_pass.stats.composition_steps);
  }
}

}  // namespace
}  // namespace voxstore::render
