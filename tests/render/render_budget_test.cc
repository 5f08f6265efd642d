// The Renderer's memory budget (RendererOptions::memory_budget, render/render_budget.h) is the
// total: the peak of the blocks alive during a frame — cached, pinned by the threads' block memos
// or in use — stays within it, on a volume whose blocks take many times the budget, and the
// frames equal those of an unbudgeted renderer.
#include <gtest/gtest.h>

#include "render/render_budget.h"
#include "tests/render/public_renderer_support.h"
#include "tests/render/test_volumes.h"
#include "voxstore/render.h"

namespace voxstore {
namespace {

constexpr size_t kBudget = size_t{2} << 20;

class RenderBudgetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // 128³: 4,096 blocks of 8³ (12 MiB as cached floats, as much again for the gradients).
    testing::ArrayVolumeSource<uint8_t> source(dims_, testing::WavyField(dims_));
    step_ = testing::IngestedStep(fs_.get(), "store", &source);
    ASSERT_NE(step_, nullptr);
  }
  Camera View(ViewKind kind, double phi) const { return MakeViewCamera(kind, phi, 20, dims_, 64, 64); }

  Dims dims_{128, 128, 128};
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  std::shared_ptr<const Step> step_;
};

void ExpectWithinBudget(const FrameStats& s) {
  EXPECT_GT(s.cache.evictions, 0);  // the budget binds
  EXPECT_GT(s.cache.peak_bytes, 0u);
  EXPECT_LE(s.cache.peak_bytes, kBudget);
  EXPECT_LE(s.cache.resident_bytes, s.cache.peak_bytes);
}

TEST_F(RenderBudgetTest, ThePeakOfCachesMemosAndBlocksInUseStaysWithinTheBudget) {
  auto roomy = Renderer::Open(step_).value();
  auto tight = Renderer::Open(step_, {.memory_budget = kBudget}).value();
  const auto tf = TransferFunction::FromJson(testing::kWidgetsTransferFunction, "widgets").value();
  for (double phi : {30.0, 120.0}) {
    SCOPED_TRACE(phi);
    const Camera far = View(ViewKind::kFar, phi);
    auto dvr = tight->RenderDvr(far, tf, {.threads = 4});
    auto dvr_ref = roomy->RenderDvr(far, tf, {.threads = 4});
    ASSERT_TRUE(dvr.ok() && dvr_ref.ok());
    ExpectWithinBudget(dvr->stats);
    testing::ExpectSameImage(dvr->image, dvr_ref->image);
    // A close isosurface view opens a third cache (blocks of 4³); the three share the budget.
    const Camera close = View(ViewKind::kClose, phi);
    auto iso = tight->RenderIsosurface(close, {.iso = 131.5, .block_size = 4, .threads = 4});
    auto iso_ref = roomy->RenderIsosurface(close, {.iso = 131.5, .block_size = 4, .threads = 4});
    ASSERT_TRUE(iso.ok() && iso_ref.ok());
    ExpectWithinBudget(iso->stats);
    testing::ExpectSameImage(iso->image, iso_ref->image);
  }
}

TEST(RenderMemoryPlanTest, MemosTakeAtMostHalfAndTheCachesTheRest) {
  constexpr size_t kBlock = 3000;
  // Roomy: the memos keep their largest size.
  const render::RenderMemoryPlan roomy = render::PlanRenderMemory(size_t{1} << 30, 2, 2 * kBlock, kBlock, 2);
  EXPECT_EQ(roomy.memo_slot_bits, render::kMaxMemoSlotBits);
  const size_t fixed = 2 * ((size_t{2 * kBlock} << render::kMaxMemoSlotBits) + render::kBlocksInUsePerThread * kBlock);
  EXPECT_EQ(roomy.cache_bytes, ((size_t{1} << 30) - fixed) / 2);
  // 1 MiB over 4 threads of 6,000-byte slots: 21 slots each fit in half, so 16.
  const render::RenderMemoryPlan tight = render::PlanRenderMemory(size_t{1} << 20, 4, 2 * kBlock, kBlock, 2);
  EXPECT_EQ(tight.memo_slot_bits, 4);
  EXPECT_EQ(tight.cache_bytes, ((size_t{1} << 20) - 4 * (16 * 2 * kBlock + 8 * kBlock)) / 2);
  // Below the working minimum: one slot, no cache.
  const render::RenderMemoryPlan tiny = render::PlanRenderMemory(1024, 2, kBlock, kBlock, 1);
  EXPECT_EQ(tiny.memo_slot_bits, 0);
  EXPECT_EQ(tiny.cache_bytes, 0u);
}

}  // namespace
}  // namespace voxstore
