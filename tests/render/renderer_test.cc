// The public Renderer (voxstore/render.h) against the casters it wraps, driven the way a viewer
// drives it: many frames of one step, changing views, modes and budgets, from several threads.
#include "voxstore/render.h"

#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "render/dvr_renderer.h"
#include "render/gradient.h"
#include "render/iso_renderer.h"
#include "render/paged_volume.h"
#include "render/transfer_function.h"
#include "tests/render/public_renderer_support.h"
#include "tests/render/test_volumes.h"

namespace voxstore {
namespace {

constexpr size_t kUnlimited = size_t{1} << 40;

// Cancels once it has been told of `after` finished tiles.
class CancelAfter final : public Progress {
 public:
  explicit CancelAfter(uint64_t after) : after_(after) {}
  void Start(uint64_t total) override { total_ = total; }
  void Advance(uint64_t done) override { done_ += done; }
  bool Cancelled() const override { return done_ >= after_; }
  uint64_t total() const { return total_; }

 private:
  const uint64_t after_;
  std::atomic<uint64_t> total_{0}, done_{0};
};

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::ArrayVolumeSource<uint8_t> source(dims_, testing::WavyField(dims_, 6));
    step_ = testing::IngestedStep(fs_.get(), "store", &source);
    ASSERT_NE(step_, nullptr);
  }
  std::unique_ptr<Renderer> Open(size_t budget = kUnlimited) {
    return Renderer::Open(step_, {.memory_budget = budget}).value();
  }
  Camera View(ViewKind kind, double phi = 45, double theta = 22.5) const {
    return MakeViewCamera(kind, phi, theta, dims_, 48, 40);
  }
  // The isosurface as the caster renders it over a volume of its own.
  Image ReferenceIso(const Camera& camera, double iso, int b) const {
    auto volume = render::OpenStepPagedVolume(*step_, b, kUnlimited).value();
    return render::RenderIsosurface(volume.get(), camera, {iso, 22, 2, true}).value().image;
  }
  Image ReferenceDvr(const Camera& camera, const render::TransferFunction& tf) const {
    auto values = render::OpenStepPagedVolume(*step_, 8, kUnlimited).value();
    std::unique_ptr<render::PagedVolume> gradient;
    if (tf.uses_gradient()) gradient = render::OpenGradientVolume(values.get(), kUnlimited, 2).value();
    render::DvrRenderOptions options;
    options.threads = 2;
    return render::RenderVolumeDvr({values.get(), gradient.get()}, camera, tf, options).value().image;
  }

  Dims dims_{40, 36, 32};
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::shared_ptr<const Step> step_;
};

TEST_F(RendererTest, FramesEqualTheCastersForEveryViewAndMode) {
  auto renderer = Open();
  const auto tf = TransferFunction::FromJson(testing::kWidgetsTransferFunction, "widgets").value();
  for (ViewKind kind : {ViewKind::kFar, ViewKind::kClose}) {
    const Camera camera = View(kind);
    auto iso = renderer->RenderIsosurface(camera, {.iso = 131.5, .threads = 2});
    ASSERT_TRUE(iso.ok()) << iso.status().message();
    const int b = renderer->IsosurfaceBlockSize(camera, {});
    EXPECT_EQ(iso->stats.block_size, b);
    testing::ExpectSameImage(iso->image, ReferenceIso(camera, 131.5, b));
    auto dvr = renderer->RenderDvr(camera, tf, {.threads = 2});
    ASSERT_TRUE(dvr.ok()) << dvr.status().message();
    testing::ExpectSameImage(dvr->image, ReferenceDvr(camera, tf.internal()));
    EXPECT_EQ(dvr->stats.mode, "dvr");
    EXPECT_GT(dvr->stats.composition_steps, 0);
  }
}

TEST_F(RendererTest, TheSecondFrameOfAViewFindsItsBlocksCached) {
  auto renderer = Open();
  const Camera camera = View(ViewKind::kFar);
  auto first = renderer->RenderIsosurface(camera, {.iso = 131.5});
  auto second = renderer->RenderIsosurface(camera, {.iso = 131.5});
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_GT(first->stats.cache.misses + first->stats.cache.prefetched, 0);
  // Every block the first frame's rays used stayed cached; only the first frame's prefetch may
  // still be finishing a batch (counted as prefetched in the second frame).
  EXPECT_EQ(second->stats.cache.misses, 0);
  EXPECT_GT(second->stats.cache.hits, 0);
  testing::ExpectSameImage(first->image, second->image);
}

TEST_F(RendererTest, ABudgetOfAFewBlocksChangesTheReadsNotTheImage) {
  const auto tf = TransferFunction::FromJson(testing::kWidgetsTransferFunction, "widgets").value();
  constexpr size_t kBudget = 16 * 9 * 9 * 9 * sizeof(float);  // 16 blocks of 8³, for every cache together
  auto roomy = Open();
  auto tight = Open(kBudget);
  for (double phi : {15.0, 75.0}) {
    const Camera camera = View(ViewKind::kFar, phi);
    auto a = roomy->RenderDvr(camera, tf, {});
    auto b = tight->RenderDvr(camera, tf, {});
    ASSERT_TRUE(a.ok() && b.ok());
    testing::ExpectSameImage(a->image, b->image);
    EXPECT_GT(b->stats.cache.evictions, 0);
    EXPECT_LE(b->stats.cache.resident_bytes, kBudget);
    // An isosurface of a close view adds a cache of 4³ blocks; the three share the budget.
    const Camera close = View(ViewKind::kClose, phi);
    auto iso_roomy = roomy->RenderIsosurface(close, {.iso = 131.5});
    auto iso_tight = tight->RenderIsosurface(close, {.iso = 131.5});
    ASSERT_TRUE(iso_roomy.ok() && iso_tight.ok());
    ASSERT_EQ(iso_tight->stats.block_size, 4);
    testing::ExpectSameImage(iso_roomy->image, iso_tight->image);
    EXPECT_LE(iso_tight->stats.cache.resident_bytes, kBudget);
    EXPECT_GT(iso_roomy->stats.cache.resident_bytes, kBudget);
  }
}

TEST_F(RendererTest, AProgressStopsTheFrame) {
  auto renderer = Open();
  CancelAfter cancel(1);
  auto frame = renderer->RenderIsosurface(View(ViewKind::kFar), {.iso = 131.5, .k = 0}, &cancel);
  ASSERT_FALSE(frame.ok());
  EXPECT_EQ(frame.status().code(), Status::Code::kCancelled);
  EXPECT_EQ(cancel.total(), 6u * 5u);  // 48x40 in 8x8 tiles
  // The renderer stays usable.
  EXPECT_TRUE(renderer->RenderIsosurface(View(ViewKind::kFar), {.iso = 131.5}).ok());
  CancelAfter never(~uint64_t{0});
  EXPECT_TRUE(renderer->RenderDvr(View(ViewKind::kFar), TransferFunction::Preset("rmi", ScalarType::kUint8).value(), {}, &never).ok());
  EXPECT_GT(never.total(), 0u);
}

TEST_F(RendererTest, FramesFromSeveralThreadsEqualOneAtATime) {
  auto renderer = Open();
  const auto tf = TransferFunction::Preset("rmi", ScalarType::kUint8).value();
  const Camera far = View(ViewKind::kFar), close = View(ViewKind::kClose, 60, 10);
  const Image iso_far = renderer->RenderIsosurface(far, {.iso = 131.5}).value().image;
  const Image dvr_close = renderer->RenderDvr(close, tf, {}).value().image;
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int n = 0; n < 3; ++n) {
        auto f = t % 2 ? renderer->RenderDvr(close, tf, {.threads = 1})
                       : renderer->RenderIsosurface(far, {.iso = 131.5, .threads = 1});
        const Image& expected = t % 2 ? dvr_close : iso_far;
        if (!f.ok() || f->image.rgba != expected.rgba || f->image.depth != expected.depth) ++wrong;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
}

TEST_F(RendererTest, BadArgumentsAreOneLineErrors) {
  auto renderer = Open();
  const Camera camera = View(ViewKind::kFar);
  auto expect_invalid = [](const Result<Frame>& r, const std::string& message) {
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), Status::Code::kInvalidArgument);
    EXPECT_EQ(r.status().message(), message);
  };
  expect_invalid(renderer->RenderIsosurface(camera, {.iso = 300}), "isovalue 300: outside the range of uint8 (0..255)");
  expect_invalid(renderer->RenderIsosurface(camera, {.iso = 100, .block_size = 5}),
                 "block size 5: expected 0 (auto), 4 or 8");
  expect_invalid(renderer->RenderIsosurface(camera, {.iso = 100, .k = -1}), "k -1: expected >= 0");
  expect_invalid(renderer->RenderIsosurface(camera, {.iso = 100, .threads = -2}),
                 "threads -2: expected >= 0 (0 = every core)");
  Camera blind = camera;
  blind.center = blind.eye;
  expect_invalid(renderer->RenderIsosurface(blind, {.iso = 100}), "camera: eye and center must differ");
  const auto tf = TransferFunction::FromJson(testing::kWidgetsTransferFunction, "widgets").value();
  EXPECT_FALSE(renderer->RenderDvr(camera, tf, {.preintegrate = true}).ok());
  EXPECT_FALSE(TransferFunction::FromJson("{", "tf.json").ok());
  EXPECT_EQ(TransferFunction::Preset("nope", ScalarType::kUint8).status().code(), Status::Code::kNotFound);
  EXPECT_FALSE(Renderer::Open(nullptr).ok());
}

TEST_F(RendererTest, StatisticsAsJsonCarryTheFramesFigures) {
  auto renderer = Open();
  auto frame = renderer->RenderIsosurface(View(ViewKind::kFar), {.iso = 131.5, .threads = 2});
  ASSERT_TRUE(frame.ok());
  const auto j = nlohmann::json::parse(FrameStatsToJson(frame->stats));
  EXPECT_EQ(j["mode"], "iso");
  EXPECT_EQ(j["width"], 48);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["rays"], frame->stats.rays);
  EXPECT_EQ(j["intersections"], frame->stats.intersections);
  EXPECT_EQ(j["cache"]["misses"], frame->stats.cache.misses);
  ASSERT_EQ(j["per_thread"].size(), 2u);
  int64_t rays = 0;
  for (const auto& t : j["per_thread"]) rays += t["rays"].get<int64_t>();
  EXPECT_EQ(rays, frame->stats.rays);
}

}  // namespace
}  // namespace voxstore
