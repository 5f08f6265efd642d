#include "render/dvr_tracer.h"

#include <algorithm>
#include <utility>

#include "render/cpu_dispatch.h"
#include "render/dvr_sampling.h"

namespace voxstore::render {

using dvr_internal::BlockSamples;
using dvr_internal::CornerValues;
using dvr_internal::FirstSampleAtOrAfter;
using dvr_internal::Headlight;
using dvr_internal::RayAccumulator;
using dvr_internal::ToVec;
using dvr_internal::Trilinear;

namespace {

constexpr double kNodeSlack = 1e-6;  // enlargement of culling boxes (voxels); sampling uses exact boxes

const index::ValueRange kZeroRange{0, 0};

bool RayMeetsBox(const Ray& ray, const Vec3& lo, const Vec3& hi) {
  const Vec3 slack{kNodeSlack, kNodeSlack, kNodeSlack};
  double t0, t1;
  return RayBox(ray, lo - slack, hi + slack, &t0, &t1) && t1 >= 0;
}

}  // namespace

BlockClass DvrTracer::ClassifyBonoNode(uint32_t node) const {
  return frame_.discrimination->Classify(values_->bono().nodes()[node].range,
                                         gradient_ ? gradient_->bono().nodes()[node].range : kZeroRange);
}

Status DvrTracer::FillExtra(const CachedBlock& block, DvrBlockExtra* extra) const {
  if (gradient_) {
    VOXSTORE_ASSIGN_OR_RETURN(extra->gradient, gradient_->cache().Get(block.id));
  }
  const index::BlockOctree& octree = block.octree;
  const index::BlockOctree* gradients = extra->gradient ? &extra->gradient->octree : nullptr;
  auto ranges = [&](int level, int x, int y, int z) {
    return std::pair{octree.node(level, x, y, z), gradients ? gradients->node(level, x, y, z) : kZeroRange};
  };
  const BlockDiscrimination& d = *frame_.discrimination;
  // A leaf's ranges lie within its block's: where every cell of the block's is visible (most
  // blocks under a function that is nowhere zero), a leaf is visible exactly when it is not
  // empty, and the table look-up per leaf is saved.
  const auto [value, gradient] = ranges(0, 0, 0, 0);
  const bool all_visible = d.AllVisible(value, gradient);
  const int leaf = octree.leaf_level(), n = 1 << leaf;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const auto [v, g] = ranges(leaf, x, y, z);
        if (all_visible ? d.NonEmpty(v, g) : d.Classify(v, g) != BlockClass::kTransparent) {
          extra->visible_leaves |= uint64_t{1} << (x + n * (y + n * z));
        }
      }
  return Status::Ok();
}

Result<const DvrBlockMemo::Slot*> DvrTracer::MemoBlock(uint32_t id, DvrBlockMemo* memo) const {
  return memo->Get(values_->cache(), id, [this](const CachedBlock& b, DvrBlockExtra* e) { return FillExtra(b, e); });
}

void DvrTracer::BlockBox(uint32_t id, std::array<int64_t, 3>* origin, std::array<int, 3>* cells) const {
  const int64_t b = grid_->b();
  const Dims& d = grid_->dims();
  const uint32_t row = id / block_counts_[0];
  *origin = {int64_t{id % block_counts_[0]} * b, int64_t{row % block_counts_[1]} * b, int64_t{row / block_counts_[1]} * b};
  *cells = {static_cast<int>(std::min(b, d.x - 1 - (*origin)[0])), static_cast<int>(std::min(b, d.y - 1 - (*origin)[1])),
            static_cast<int>(std::min(b, d.z - 1 - (*origin)[2]))};
}

Status DvrTracer::TraceBlock(const Ray& ray, uint32_t id, DvrBlockMemo* memo, DvrRayState* state,
                             DvrRayWork* work) const {
  ++work->traversal_steps;
  std::array<int64_t, 3> origin;
  std::array<int, 3> cells;
  BlockBox(id, &origin, &cells);
  const Vec3 lo = ToVec(origin);
  double t0, t1;
  if (!RayBox(ray, lo, lo + Vec3{double(cells[0]), double(cells[1]), double(cells[2])}, &t0, &t1) || t1 < 0) {
    return Status::Ok();
  }
  VOXSTORE_ASSIGN_OR_RETURN(const DvrBlockMemo::Slot* slot, MemoBlock(id, memo));
  if (slot->payload.visible_leaves == 0) return Status::Ok();
  CompositeSpan(ray, *slot, lo, cells, std::max(t0, 0.0), t1, state, work);
  return Status::Ok();
}

void DvrTracer::CompositeSpan(const Ray& ray, const DvrBlockMemo::Slot& slot, const Vec3& o,
                              const std::array<int, 3>& cells, double t0, double t1, DvrRayState* state,
                              DvrRayWork* work) const {
  const double step = frame_.step;
  const int64_t end = FirstSampleAtOrAfter(t1, step, inv_step_);  // the samples i·Δt < t1
  const int64_t i = FirstSampleAtOrAfter(t0, step, inv_step_);
  if (i >= end || state->done) return;
  WithClassifier([&](auto classify) { CompositeSamples(ray, slot, o, cells, i, end, state, work, classify); });
}

template <typename Classify>
VOXSTORE_CPU_CLONES
void DvrTracer::CompositeSamples(const Ray& ray, const DvrBlockMemo::Slot& slot, const Vec3& o,
                                 const std::array<int, 3>& cells, int64_t i, int64_t end, DvrRayState* state,
                                 DvrRayWork* work, Classify classify) const {
  const double step = frame_.step;
  const int side = side_, leaves = leaves_;
  const BlockSamples block(slot, side);
  RayAccumulator<Classify::kSegments> ray_sum(*state, frame_);
  // Positions relative to the block's first vertex: the block-entry sample's is exact, later ones
  // step by Δt·dir in float (drift ~1e-5 voxel over a block, far below what moves a sample's value
  // by 1/255).
  const Vec3 entry = ray.origin + ray.dir * (static_cast<double>(i) * step) - o;
  Float4 local = {static_cast<float>(entry.x), static_cast<float>(entry.y), static_cast<float>(entry.z), 0};
  const Float4 delta = {static_cast<float>(ray.dir.x * step), static_cast<float>(ray.dir.y * step),
                        static_cast<float>(ray.dir.z * step), 0};
  const Int4 last_cell = {cells[0] - 1, cells[1] - 1, cells[2] - 1, 0};
  float cv[8], cg[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (; i < end; ++i, local += delta) {
    // Truncation is floor for local >= 0 and clamps to 0 below it, like floor then clamp. A
    // sample lies in the block's box up to rounding, so w is in [0, 1] up to rounding.
    Int4 c = __builtin_convertvector(local, Int4);
    c = c < last_cell ? c : last_cell;
    const Int4 leaf = c >> 1;
    if (!((block.visible >> (leaf[0] + leaves * (leaf[1] + leaves * leaf[2]))) & 1)) continue;
    // The corners are gathered for every sample: a branch on "same cell as the last sample" is
    // mispredicted too often to pay (half the samples change cells at Δt = 0.5).
    const Float4 w = local - __builtin_convertvector(c, Float4);
    const int base = c[0] + side * (c[1] + side * c[2]);
    CornerValues(block.values + base, block.dy, block.dz, cv);
    if (block.gradients) CornerValues(block.gradients + base, block.dy, block.dz, cg);
    const float v = Trilinear(cv, w);
    const Float4 rgba = classify(v, block.gradients ? Trilinear(cg, w) : 0.f, ray_sum.Follows(i), ray_sum.last_value);
    if (ray_sum.Add(i, v, rgba, [&] { return Headlight(cv, w[0], w[1], w[2], ray.dir); })) break;
  }
  ray_sum.Store(state, work);
}

Status DvrTracer::TraceBonoNode(const Ray& ray, uint32_t index, const std::array<int64_t, 3>& origin,
                                std::span<const uint32_t> skip, DvrBlockMemo* memo, DvrRayState* state,
                                DvrRayWork* work) const {
  if (ClassifyBonoNode(index) == BlockClass::kTransparent) return Status::Ok();
  const index::BonoTree& bono = values_->bono();
  const index::BonoTree::Node& node = bono.nodes()[index];
  if (node.leaf()) {
    if (std::find(skip.begin(), skip.end(), node.first) != skip.end()) return Status::Ok();
    return TraceBlock(ray, node.first, memo, state, work);
  }
  ++work->traversal_steps;
  const BlockGrid& grid = values_->grid();
  const Dims& d = grid.dims();
  const int64_t span = int64_t{grid.b()} << node.level;
  const Vec3 hi{double(std::min(origin[0] * grid.b() + span, d.x - 1)),
                double(std::min(origin[1] * grid.b() + span, d.y - 1)),
                double(std::min(origin[2] * grid.b() + span, d.z - 1))};
  if (!RayMeetsBox(ray, ToVec(origin) * grid.b(), hi)) return Status::Ok();
  for (int i = 0; i < 8 && !state->done; ++i) {
    const int c = i ^ ray.sign_mask;
    if (!((node.child_mask >> c) & 1)) continue;
    VOXSTORE_RETURN_IF_ERROR(TraceBonoNode(ray, bono.Child(node, c), index::BonoTree::ChildOrigin(origin, node.level, c),
                                           skip, memo, state, work));
  }
  return Status::Ok();
}

Status DvrTracer::TraceVolume(const Ray& ray, std::span<const uint32_t> skip, DvrBlockMemo* memo,
                              DvrRayState* state, DvrRayWork* work) const {
  if (state->done) return Status::Ok();
  return TraceBonoNode(ray, 0, {0, 0, 0}, skip, memo, state, work);
}

}  // namespace voxstore::render
