// DvrTracer: the per-ray work of direct volume rendering (dissertation §6.1.3), shared by the
// hybrid caster (lists, then BONO continuation) and the k = 0 baseline (BONO traversal only).
//
// Sampling follows DESIGN.md ("DVR sampling"): sample i sits at t = i·Δt from the eye; α =
// 1 − exp(−opacity·Δt) (StepSampleTable for 1D functions, StepAlphaTable for 2D); front-to-back C += (1 − A)·α·rgb, A += (1 − A)·α (eqs. 2.2–2.3); a ray
// stops once A >= ert. A block owns the samples with t in [t_enter, t_exit) of its exact box, so
// blocks, which tile space, own disjoint samples and skipping a block never moves a sample.
// Transparent BONO nodes and blocks (block_discrimination.h) are skipped; inside a block, the
// samples that fall in a transparent leaf of its min/max octree (2 × 2 × 2 cells) are skipped too,
// through a per-block mask of the visible leaves. A sample is the trilinear interpolant of its
// cell's values (and of its vertex gradient magnitudes), which is the same from either block at
// a shared face.
// With --preintegrate the sample's segment [t_(i−1), t_i] is pre-integrated when sample i − 1 was
// also composited (else the point model is used). With --shading the colour is scaled by
// ambient + diffuse·|n·d| (headlight) with n the gradient of the trilinear interpolant.
// The hybrid caster traces the four rays of a 2 × 2 pixel group through their shared list
// together (TraceGroupBlock): one block look-up per group and block, and each sample index's
// positions, cells, corners and trilinear values for the four rays in the lanes of a Float4, and
// the four rays' sums composited in Float4 lanes; each ray composites the same samples with the
// same float operations as alone.
// Committed once per frame; thread-safe: the Trace* methods may run concurrently on distinct
// ray states and distinct DvrBlockMemo objects (one per thread).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>

#include "render/block_discrimination.h"
#include "render/block_memo.h"
#include "render/float4.h"
#include "render/iso_tracer.h"
#include "render/paged_volume.h"
#include "render/transfer_function.h"
#include "render/transfer_function_preintegration.h"
#include "render/transfer_function_step_table.h"

namespace voxstore::render {

// What one frame composites with.
struct DvrFrame {
  const TransferFunction* tf = nullptr;
  const PreintegratedTransferFunction* preintegrated = nullptr;  // null: point sampling
  const BlockDiscrimination* discrimination = nullptr;
  double step = 0.5;  // Δt
  double ert = 0.99;  // early ray termination threshold (1 = off)
  bool shading = false;
};

// The accumulated colour of one ray (float: it is composited in the lanes of a Float4; the
// rounding over a ray stays far below 1/255).
struct DvrRayState {
  float rgb[3] = {0, 0, 0};
  float alpha = 0;
  double first_t = std::numeric_limits<double>::infinity();  // first sample with α > 0 (the Z value)
  int64_t last_index = std::numeric_limits<int64_t>::min();   // last composited sample
  float last_value = 0;
  bool done = false;  // reached ert
};

struct DvrRayWork {
  int64_t traversal_steps = 0;    // BONO nodes and blocks visited
  int64_t composition_steps = 0;  // samples evaluated and composited
};

// What the DVR caster keeps with a memoised block (block_memo.h): the gradient-magnitude block
// (null for 1D transfer functions) and the mask of the block's visible octree leaves under the
// frame's transfer function.
struct DvrBlockExtra {
  std::shared_ptr<const CachedBlock> gradient;
  uint64_t visible_leaves = 0;  // bit l: octree leaf l is not transparent
};
// One per thread.
using DvrBlockMemo = BlockMemo<DvrBlockExtra>;

// The rays of one 2 × 2 pixel group, traced through the group's block list together: lane r is
// the ray of pixel (r & 1, r >> 1) of the group. The rays are not owned.
struct DvrRayGroup {
  // Sets rays[r] = &rays_in[r] and the lanes below from them.
  void SetRays(const std::array<Ray, 4>& rays_in);

  std::array<const Ray*, 4> rays{};
  std::array<DvrRayState, 4> states;
  std::array<DvrRayWork, 4> work;
  int lanes = 0;  // bit r: ray r exists (its pixel lies in the image)
  // Per axis, lane r: ray r's origin, direction, inverse direction, and whether its direction is
  // 0 there (any_flat: for some ray and axis), for the box tests and sample positions of the four
  // rays in vector operations.
  Double4 origin[3], dir[3], inv_dir[3];
  Long4 flat[3];
  bool any_flat = false;
};

class DvrTracer {
 public:
  // `gradient` is the magnitude volume (gradient.h), required when frame.tf uses gradients.
  DvrTracer(PagedVolume* values, PagedVolume* gradient, const DvrFrame& frame)
      : values_(values), gradient_(gradient), frame_(frame),
        grid_(&values->grid()),
        block_counts_{static_cast<uint32_t>(grid_->counts().x), static_cast<uint32_t>(grid_->counts().y)},
        side_(values->grid().side()), leaves_(values->grid().b() / 2), inv_step_(1 / frame.step),
        alpha_(frame.tf->PeakOpacity(), static_cast<float>(frame.step)) {
    if (!frame.tf->two_d() && !frame.tf->points().empty()) samples_.emplace(*frame.tf, static_cast<float>(frame.step));
  }

  // Class of BONO node `node` (same index in both BONO trees).
  BlockClass ClassifyBonoNode(uint32_t node) const;
  // Composites the samples of block `id` in its visible octree leaves into *state (nothing when
  // the ray misses the block's box); counts one traversal step.
  Status TraceBlock(const Ray& ray, uint32_t id, DvrBlockMemo* memo, DvrRayState* state, DvrRayWork* work) const;
  // TraceBlock for every ray of `group` in group->lanes that is not done, sharing the block's
  // look-up; the four rays' positions, cells, corners and trilinear values at one sample index
  // are computed in the lanes of a Float4, so each ray composites the same samples as TraceBlock.
  Status TraceGroupBlock(uint32_t id, DvrBlockMemo* memo, DvrRayGroup* group) const;
  // Composites every non-transparent block front to back, skipping those in `skip`.
  Status TraceVolume(const Ray& ray, std::span<const uint32_t> skip, DvrBlockMemo* memo, DvrRayState* state,
                     DvrRayWork* work) const;

 private:
  // Reads block `id`'s gradient block (if any) and classifies its octree leaves.
  Status FillExtra(const CachedBlock& block, DvrBlockExtra* extra) const;
  // Block `id` through the thread's memo, its DvrBlockExtra filled on a miss (FillExtra).
  Result<const DvrBlockMemo::Slot*> MemoBlock(uint32_t id, DvrBlockMemo* memo) const;
  // Samples with t in [t0, t1) of the block in `slot` (first vertex `origin`, `cells` real cells
  // per axis) whose cells lie in visible leaves.
  void CompositeSpan(const Ray& ray, const DvrBlockMemo::Slot& slot, const Vec3& origin,
                     const std::array<int, 3>& cells, double t0, double t1, DvrRayState* state,
                     DvrRayWork* work) const;
  // CompositeSpan's loop over samples [i, end) with the transfer function's model `classify`:
  // Float4 classify(float value, const float gradient_corners[8], Float4 weights, bool follows,
  // float previous_value) gives (r, g, b, α) of the sample (`follows`: the previous sample was
  // composited and had `previous_value`).
  template <typename Classify>
  void CompositeSamples(const Ray& ray, const DvrBlockMemo::Slot& slot, const Vec3& origin,
                        const std::array<int, 3>& cells, int64_t i, int64_t end, DvrRayState* state,
                        DvrRayWork* work, Classify classify) const;
  // The samples [first[r], end[r]) of each ray r in `lanes` through the block in `slot`, like
  // CompositeSamples per ray.
  template <typename Classify>
  void CompositeGroupSamples(const DvrBlockMemo::Slot& slot, const Vec3& origin, const std::array<int, 3>& cells,
                             const std::array<int64_t, 4>& first, const std::array<int64_t, 4>& end, int lanes,
                             DvrRayGroup* group, Classify classify) const;
  // The transfer function's model for CompositeSamples / CompositeGroupSamples, passed to `run`.
  template <typename Run>
  void WithClassifier(Run&& run) const;
  // The first vertex and real cells of block `id` (BlockGrid::Origin, CellExtent) with 32-bit
  // divisions by the block counts kept by the tracer (BlockGrid::counts() divides too).
  void BlockBox(uint32_t id, std::array<int64_t, 3>* origin, std::array<int, 3>* cells) const;
  Status TraceBonoNode(const Ray& ray, uint32_t node, const std::array<int64_t, 3>& origin,
                       std::span<const uint32_t> skip, DvrBlockMemo* memo, DvrRayState* state,
                       DvrRayWork* work) const;

  PagedVolume* values_;
  PagedVolume* gradient_;
  DvrFrame frame_;
  const BlockGrid* grid_;   // values_->grid()
  uint32_t block_counts_[2];  // blocks along x and y
  int side_;                // the values_ blocks' vertices per axis
  int leaves_;              // octree leaves (2 × 2 × 2 cells) per block axis
  double inv_step_;         // 1 / frame_.step
  StepAlphaTable alpha_;                   // the point model's α for frame_.step (2D functions)
  std::optional<StepSampleTable> samples_;  // the point model of a 1D function
};

}  // namespace voxstore::render
