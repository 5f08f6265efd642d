// The CT presets are defined in Hounsfield units: a CT stored as HU + 1024 in uint16 (the Visible
// Human convention) and the same CT rescaled to HU in int16 (DICOM, NIfTI) render the same image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "tests/render/public_renderer_support.h"
#include "tests/render/test_volumes.h"
#include "voxstore/render.h"

namespace voxstore {
namespace {

constexpr Dims kDims{40, 36, 32};

// Air around a soft-tissue ball (40 HU, its skin a smooth ramp from air) holding a bone ball (1500 HU).
double Hounsfield(double x, double y, double z) {
  const double r = std::sqrt((x - 20.0) * (x - 20.0) + (y - 18.0) * (y - 18.0) + (z - 16.0) * (z - 16.0));
  if (r < 6) return 1500;
  const double tissue = std::clamp((13.0 - r) / 2.0, 0.0, 1.0);
  return -1000 + tissue * 1040;
}

template <typename T>
std::shared_ptr<const Step> CtStep(FileSystem* fs, const std::string& path, double offset) {
  testing::ArrayVolumeSource<T> source(kDims, testing::SampleField<T>(kDims, [&](double x, double y, double z) {
    return std::lround(Hounsfield(x, y, z) + offset);
  }));
  return testing::IngestedStep(fs, path, &source);
}

// The preset for samples of `type` (the step's own unless told otherwise).
Image RenderPreset(std::shared_ptr<const Step> step, const std::string& preset, std::optional<ScalarType> type = {}) {
  auto renderer = Renderer::Open(step).value();
  const Camera camera = MakeViewCamera(ViewKind::kFar, 30, 20, kDims, 64, 56);
  auto tf = TransferFunction::Preset(preset, type.value_or(step->info().type));
  EXPECT_TRUE(tf.ok()) << tf.status().message();
  auto frame = renderer->RenderDvr(camera, *tf, {.step = 0.5});
  EXPECT_TRUE(frame.ok()) << frame.status().message();
  return frame->image;
}

TEST(HounsfieldPresetTest, OffsetsFollowTheSampleType) {
  EXPECT_EQ(HounsfieldOffset(ScalarType::kUint16), 1024);
  EXPECT_EQ(HounsfieldOffset(ScalarType::kUint8), 1024);
  EXPECT_EQ(HounsfieldOffset(ScalarType::kInt16), 0);
  EXPECT_EQ(HounsfieldOffset(ScalarType::kFloat32), 0);
}

TEST(HounsfieldPresetTest, CtStoredAsHuPlus1024AndAsHuRenderTheSame) {
  auto fs = NewMemoryFileSystem();
  const auto shifted = CtStep<uint16_t>(fs.get(), "uint16", 1024);
  const auto hounsfield = CtStep<int16_t>(fs.get(), "int16", 0);
  for (const char* preset : {"ct-bone", "ct-skin"}) {
    SCOPED_TRACE(preset);
    const Image a = RenderPreset(shifted, preset), b = RenderPreset(hounsfield, preset);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    int covered = 0;
    float largest = 0;
    for (size_t i = 0; i < a.rgba.size(); i += 4) {
      covered += a.rgba[i + 3] > 0.05f;
      for (size_t c = 0; c < 4; ++c) largest = std::max(largest, std::fabs(a.rgba[i + c] - b.rgba[i + c]));
    }
    EXPECT_GT(covered, 100) << "the preset shows the CT (not an empty image)";
    EXPECT_LE(largest, 1.0f / 255) << "the same CT in HU + 1024 and in HU";
  }
  // Without the offset (the HU + 1024 preset over the HU samples) the bone looks otherwise.
  const Image unshifted = RenderPreset(hounsfield, "ct-bone", ScalarType::kUint16);
  const Image shown = RenderPreset(hounsfield, "ct-bone");
  float largest = 0;
  for (size_t i = 0; i < shown.rgba.size(); ++i) largest = std::max(largest, std::fabs(shown.rgba[i] - unshifted.rgba[i]));
  EXPECT_GT(largest, 0.1f);
}

}  // namespace
}  // namespace voxstore
