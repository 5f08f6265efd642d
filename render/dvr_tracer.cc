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

// The trilinear interpolant of the cell whose corner k (bits x, y, z) is a[base + corner[k]], at
// weights w: seven lerps (exact at the corners).
double Trilinear(const float* a, int base, const int* corner, const double* w) {
  auto lerp = [](double p, double q, double t) { return p + (q - p) * t; };
  const float* c = a + base;
  const double y0 = lerp(lerp(c[corner[0]], c[corner[1]], w[0]), lerp(c[corner[2]], c[corner[3]], w[0]), w[1]);
  const double y1 = lerp(lerp(c[corner[4]], c[corner[5]], w[0]), lerp(c[corner[6]], c[corner[7]], w[0]), w[1]);
  return lerp(y0, y1, w[2]);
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
  const BlockGrid& grid = values_->grid();
  const Vec3 lo = ToVec(grid.Origin(id));
  const auto cells = grid.CellExtent(id);
  double t0, t1;
  if (!RayBox(ray, lo, lo + Vec3{double(cells[0]), double(cells[1]), double(cells[2])}, &t0, &t1) || t1 < 0) {
    return Status::Ok();
  }
  VOXSTORE_ASSIGN_OR_RETURN(
      const DvrBlockMemo::Slot* slot,
      memo->Get(values_->cache(), id, [this](const CachedBlock& b, DvrBlockExtra* e) { return FillExtra(b, e); }));
  if (slot->payload.visible_leaves == 0) return Status::Ok();
  CompositeSpan(ray, *slot, std::max(t0, 0.0), t1, state, work);
  return Status::Ok();
}

void DvrTracer::CompositeSpan(const Ray& ray, const DvrBlockMemo::Slot& slot, double t0, double t1,
                              DvrRayState* state, DvrRayWork* work) const {
  const double step = frame_.step;
  // The first sample index with i·Δt >= t0, exactly as the products compare.
  int64_t i = static_cast<int64_t>(std::ceil(t0 / step));
  while (static_cast<double>(i) * step < t0) ++i;
  while (i > 0 && static_cast<double>(i - 1) * step >= t0) --i;
  const BlockGrid& grid = values_->grid();
  const int side = grid.side();
  const int leaves = grid.b() / 2;  // octree leaves (2 × 2 × 2 cells) per axis
  const auto cells = grid.CellExtent(slot.id);
  const float* vals = slot.block->values.data();
  const float* grads = slot.payload.gradient ? slot.payload.gradient->values.data() : nullptr;
  const Vec3 o = ToVec(grid.Origin(slot.id));
  const int plane = side * side;
  const int corner[8] = {0, 1, side, side + 1, plane, plane + 1, plane + side, plane + side + 1};  // cell-relative
  const float step_f = static_cast<float>(step);
  for (; !state->done; ++i) {
    const double t = static_cast<double>(i) * step;
    if (!(t < t1)) break;
    const Vec3 local = ray.origin + ray.dir * t - o;
    int c[3];
    double w[3];
    for (int a = 0; a < 3; ++a) {
      // Truncation is floor for local >= 0 and clamps to 0 below it, like floor then clamp.
      c[a] = std::clamp(static_cast<int>(local[a]), 0, cells[a] - 1);
      w[a] = std::clamp(local[a] - c[a], 0.0, 1.0);
    }
    if (!((slot.payload.visible_leaves >> ((c[0] >> 1) + leaves * ((c[1] >> 1) + leaves * (c[2] >> 1)))) & 1)) continue;
    const int base = c[0] + side * (c[1] + side * c[2]);
    const double v = Trilinear(vals, base, corner, w);
    const double g = grads ? Trilinear(grads, base, corner, w) : 0.0;
    float rgb[3];
    double alpha;
    if (frame_.preintegrated) {
      frame_.preintegrated->Segment(state->last_index == i - 1 ? state->last_value : v, v, step, rgb, &alpha);
    } else {
      const TfSample s = frame_.tf->Evaluate(v, g);
      rgb[0] = s.r, rgb[1] = s.g, rgb[2] = s.b;
      alpha = s.opacity > 0 ? 1 - std::exp(-s.opacity * step_f) : 0.0;  // float exp: the faster libm path
    }
    state->last_index = i;
    state->last_value = v;
    ++work->composition_steps;
    if (!(alpha > 0)) continue;
    double light = 1;
    if (frame_.shading) {
      CellCorners cell;
      for (int k = 0; k < 8; ++k) cell.v[k] = vals[base + corner[k]];
      const Vec3 n = TrilinearGradient(cell, {w[0], w[1], w[2]});
      const double len = Length(n);
      light = kAmbient + (1 - kAmbient) * (len > 0 ? std::abs(Dot(n, ray.dir)) / len : 1.0);
    }
    if (state->first_t == std::numeric_limits<double>::infinity()) state->first_t = t;
    const double transmit = (1 - state->alpha) * alpha;
    for (int ch = 0; ch < 3; ++ch) state->rgb[ch] += transmit * rgb[ch] * light;
    state->alpha += transmit;
    if (state->alpha >= frame_.ert) state->done = true;
  }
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
