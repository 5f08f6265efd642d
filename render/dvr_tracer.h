// DvrTracer: the per-ray work of direct volume rendering (dissertation §6.1.3), shared by the
// hybrid caster (lists, then BONO continuation) and the k = 0 baseline (BONO traversal only).
//
// Sampling follows DESIGN.md ("DVR sampling"): sample i sits at t = i·Δt from the eye; α =
// 1 − exp(−opacity·Δt); front-to-back C += (1 − A)·α·rgb, A += (1 − A)·α (eqs. 2.2–2.3); a ray
// stops once A >= ert. A node (BONO node, block, octree node) owns the samples with t in
// [t_enter, t_exit) of its exact box, so nodes that tile space own disjoint samples and skipping a
// node never moves a sample. Transparent nodes (block_discrimination.h) are skipped, diffuse ones
// and octree leaves are sampled; a sample is the trilinear interpolant of its cell's values (and
// of its vertex gradient magnitudes), which is the same from either block at a shared face.
// With --preintegrate the sample's segment [t_(i−1), t_i] is pre-integrated when sample i − 1 was
// also composited (else the point model is used). With --shading the colour is scaled by
// ambient + diffuse·|n·d| (headlight) with n the gradient of the trilinear interpolant.
// Committed once per frame; thread-safe: the Trace* methods may run concurrently on distinct
// ray states.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>

#include "render/block_discrimination.h"
#include "render/iso_tracer.h"
#include "render/paged_volume.h"
#include "render/transfer_function.h"
#include "render/transfer_function_preintegration.h"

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

// The accumulated colour of one ray.
struct DvrRayState {
  double rgb[3] = {0, 0, 0};
  double alpha = 0;
  double first_t = std::numeric_limits<double>::infinity();  // first sample with α > 0 (the Z value)
  int64_t last_index = std::numeric_limits<int64_t>::min();   // last composited sample
  double last_value = 0;
  bool done = false;  // reached ert
};

struct DvrRayWork {
  int64_t traversal_steps = 0;    // BONO, list-block and octree nodes visited
  int64_t composition_steps = 0;  // samples evaluated and composited
};

class DvrTracer {
 public:
  // `gradient` is the magnitude volume (gradient.h), required when frame.tf uses gradients.
  DvrTracer(PagedVolume* values, PagedVolume* gradient, const DvrFrame& frame)
      : values_(values), gradient_(gradient), frame_(frame) {}

  // Class of BONO node `node` (same index in both BONO trees).
  BlockClass ClassifyBonoNode(uint32_t node) const;
  // Whether the ray (t >= 0) meets block `id`'s box; counts one traversal step.
  bool MeetsBlock(const Ray& ray, uint32_t id, DvrRayWork* work) const;
  // Composites the samples of block `id` into *state (walking its octrees).
  Status TraceBlock(const Ray& ray, uint32_t id, DvrRayState* state, DvrRayWork* work) const;
  // Composites every non-transparent block front to back, skipping those in `skip`.
  Status TraceVolume(const Ray& ray, std::span<const uint32_t> skip, DvrRayState* state, DvrRayWork* work) const;

 private:
  struct Blocks;  // the value block and, with gradients, the magnitude block
  void WalkOctree(const Ray& ray, const Blocks& blocks, int level, int x, int y, int z, DvrRayState* state,
                  DvrRayWork* work) const;
  // Samples with t in [t0, t1) inside the cells [lo, hi) (block-local) of the blocks.
  void CompositeSpan(const Ray& ray, const Blocks& blocks, const int lo[3], const int hi[3], double t0, double t1,
                     DvrRayState* state, DvrRayWork* work) const;
  Status TraceBonoNode(const Ray& ray, uint32_t node, const std::array<int64_t, 3>& origin,
                       std::span<const uint32_t> skip, DvrRayState* state, DvrRayWork* work) const;

  PagedVolume* values_;
  PagedVolume* gradient_;
  DvrFrame frame_;
};

}  // namespace voxstore::render
