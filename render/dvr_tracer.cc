#include "render/dvr_tracer.h"

#include <algorithm>
#include <cmath>

#include "render/ray_cell_intersection.h"

namespace voxstore::render {
namespace {

constexpr double kNodeSlack = 1e-6;  // enlargement of culling boxes (voxels); sampling uses exact boxes
constexpr double kAmbient = 0.2;

const index::ValueRange kZeroRange{0, 0};

Vec3 ToVec(const std::array<int64_t, 3>& a) {
  return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}

bool RayMeetsBox(const Ray& ray, const Vec3& lo, const Vec3& hi) {
  const Vec3 slack{kNodeSlack, kNodeSlack, kNodeSlack};
  double t0, t1;
  return RayBox(ray, lo - slack, hi + slack, &t0, &t1) && t1 >= 0;
}

// The trilinear interpolant of the cell with corner values c (corner k: bits x, y, z) at weights
// w (lanes x, y, z): seven lerps in float (exact at the corners).
[[gnu::always_inline]] inline float Trilinear(const float* c, Float4 w) {
  auto lerp = [](float p, float q, float t) { return p + (q - p) * t; };
  const float y0 = lerp(lerp(c[0], c[1], w[0]), lerp(c[2], c[3], w[0]), w[1]);
  const float y1 = lerp(lerp(c[4], c[5], w[0]), lerp(c[6], c[7], w[0]), w[1]);
  return lerp(y0, y1, w[2]);
}

// The first sample index i >= 0 with i·Δt >= t (t >= 0), exactly as the products compare
// (inv_step = 1 / Δt gives the first guess).
int64_t FirstSampleAtOrAfter(double t, double step, double inv_step) {
  int64_t i = static_cast<int64_t>(std::ceil(t * inv_step));
  while (static_cast<double>(i) * step < t) ++i;
  while (i > 0 && static_cast<double>(i - 1) * step >= t) --i;
  return i;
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
  const int leaf = octree.leaf_level(), n = 1 << leaf;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const BlockClass cls = frame_.discrimination->Classify(
            octree.node(leaf, x, y, z), extra->gradient ? extra->gradient->octree.node(leaf, x, y, z) : kZeroRange);
        if (cls != BlockClass::kTransparent) extra->visible_leaves |= uint64_t{1} << (x + n * (y + n * z));
      }
  return Status::Ok();
}

Status DvrTracer::TraceBlock(const Ray& ray, uint32_t id, DvrBlockMemo* memo, DvrRayState* state,
                             DvrRayWork* work) const {
  ++work->traversal_steps;
  // The block's first vertex and real cells (BlockGrid::Origin, CellExtent) with 32-bit divisions
  // by the block counts kept by the tracer (BlockGrid::counts() divides too).
  const int block_cells = grid_->b();
  const Dims& d = grid_->dims();
  const uint32_t row = id / block_counts_[0];
  const std::array<int64_t, 3> origin = {int64_t{id % block_counts_[0]} * block_cells,
                                         int64_t{row % block_counts_[1]} * block_cells,
                                         int64_t{row / block_counts_[1]} * block_cells};
  const std::array<int, 3> cells = {static_cast<int>(std::min<int64_t>(block_cells, d.x - 1 - origin[0])),
                                    static_cast<int>(std::min<int64_t>(block_cells, d.y - 1 - origin[1])),
                                    static_cast<int>(std::min<int64_t>(block_cells, d.z - 1 - origin[2]))};
  const Vec3 lo = ToVec(origin);
  double t0, t1;
  if (!RayBox(ray, lo, lo + Vec3{double(cells[0]), double(cells[1]), double(cells[2])}, &t0, &t1) || t1 < 0) {
    return Status::Ok();
  }
  VOXSTORE_ASSIGN_OR_RETURN(
      const DvrBlockMemo::Slot* slot,
      memo->Get(values_->cache(), id, [this](const CachedBlock& b, DvrBlockExtra* e) { return FillExtra(b, e); }));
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
  if (const PreintegratedTransferFunction* preintegrated = frame_.preintegrated) {
    CompositeSamples(ray, slot, o, cells, i, end, state, work,
                     [preintegrated, step](float v, const float*, Float4, bool follows, float previous) {
                       float rgb[3];
                       double alpha;
                       preintegrated->Segment(follows ? previous : v, v, step, rgb, &alpha);
                       return Float4{rgb[0], rgb[1], rgb[2], static_cast<float>(alpha)};
                     });
  } else if (samples_) {
    const StepSampleTable& table = *samples_;
    CompositeSamples(ray, slot, o, cells, i, end, state, work,
                     [&table](float v, const float*, Float4, bool, float) { return table(v); });
  } else {
    const TransferFunction& tf = *frame_.tf;
    const StepAlphaTable& alpha = alpha_;
    CompositeSamples(ray, slot, o, cells, i, end, state, work,
                     [&tf, &alpha](float v, const float* cg, Float4 w, bool, float) {
                       const TfSample s = tf.Evaluate(v, Trilinear(cg, w));
                       return Float4{s.r, s.g, s.b, alpha(s.opacity)};
                     });
  }
}

template <typename Classify>
void DvrTracer::CompositeSamples(const Ray& ray, const DvrBlockMemo::Slot& slot, const Vec3& o,
                                 const std::array<int, 3>& cells, int64_t i, int64_t end, DvrRayState* state,
                                 DvrRayWork* work, Classify classify) const {
  const double step = frame_.step;
  const int side = side_, leaves = leaves_;
  const uint64_t visible = slot.payload.visible_leaves;
  const float* vals = slot.block->values.data();
  const float* grads = slot.payload.gradient ? slot.payload.gradient->values.data() : nullptr;
  const int plane = side * side;
  const int corner[8] = {0, 1, side, side + 1, plane, plane + 1, plane + side, plane + side + 1};  // cell-relative
  // The ray's state in locals for the loop (no stores through the pointers per sample); lane 3 of
  // rgb_sum is unused. The loop keeps the transmittance T = 1 − A, so that the chain carried from
  // sample to sample is one multiply, T·(1 − α); A >= ert ⟺ T <= 1 − ert.
  Float4 rgb_sum = {state->rgb[0], state->rgb[1], state->rgb[2], 0};
  float transmittance = 1 - state->alpha, last_value = state->last_value;
  const float stop = 1 - static_cast<float>(frame_.ert);
  double first_t = state->first_t;
  int64_t last_index = state->last_index, composited = 0;
  bool done = false;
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
    if (!((visible >> (leaf[0] + leaves * (leaf[1] + leaves * leaf[2]))) & 1)) continue;
    // The corners are gathered for every sample: a branch on "same cell as the last sample" is
    // mispredicted too often to pay (half the samples change cells at Δt = 0.5).
    const Float4 w = local - __builtin_convertvector(c, Float4);
    const int base = c[0] + side * (c[1] + side * c[2]);
    for (int k = 0; k < 8; ++k) cv[k] = vals[base + corner[k]];
    if (grads)
      for (int k = 0; k < 8; ++k) cg[k] = grads[base + corner[k]];
    const float v = Trilinear(cv, w);
    Float4 rgba = classify(v, cg, w, last_index == i - 1, last_value);
    last_index = i;
    last_value = v;
    ++composited;
    const float alpha = rgba[3];
    if (!(alpha > 0)) continue;
    if (frame_.shading) {
      CellCorners cell;
      std::copy(cv, cv + 8, cell.v);
      const Vec3 n = TrilinearGradient(cell, {w[0], w[1], w[2]});
      const double len = Length(n);
      const float light =
          static_cast<float>(kAmbient + (1 - kAmbient) * (len > 0 ? std::abs(Dot(n, ray.dir)) / len : 1.0));
      rgba *= light;
    }
    if (first_t == std::numeric_limits<double>::infinity()) first_t = static_cast<double>(i) * step;
    rgb_sum += (transmittance * alpha) * rgba;
    transmittance *= 1 - alpha;
    if (transmittance <= stop) {
      done = true;
      break;
    }
  }
  for (int ch = 0; ch < 3; ++ch) state->rgb[ch] = rgb_sum[ch];
  state->alpha = 1 - transmittance;
  state->first_t = first_t;
  state->last_index = last_index;
  state->last_value = last_value;
  state->done = done;
  work->composition_steps += composited;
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
