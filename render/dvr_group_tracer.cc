#include "render/dvr_tracer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "render/cpu_dispatch.h"
#include "render/dvr_sampling.h"

namespace voxstore::render {

using dvr_internal::BlockSamples;
using dvr_internal::CornerValues;
using dvr_internal::FirstSampleAtOrAfter;
using dvr_internal::GatherCorners;
using dvr_internal::GroupAccumulator;
using dvr_internal::Headlight;
using dvr_internal::ToVec;
using dvr_internal::Trilinear;

namespace {

// The lanes of `live` whose rays have samples in the box [lo, hi], and their sample spans
// [first[r], end[r]): RayBox (t1 >= 0) and FirstSampleAtOrAfter of each ray, in vector operations
// (the same comparisons and products, so the same spans).
VOXSTORE_CPU_CLONES
int GroupSpans(const DvrRayGroup& group, int live, const Vec3& lo, const Vec3& hi, double step, double inv_step,
               std::array<int64_t, 4>* first, std::array<int64_t, 4>* end) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Double4 none{}, minus_inf = none - kInf, plus_inf = none + kInf;
  Double4 near = minus_inf, far = plus_inf;
  for (int a = 0; a < 3; ++a) {
    const Double4 o = group.origin[a];
    const Double4 ta = (lo[a] - o) * group.inv_dir[a], tb = (hi[a] - o) * group.inv_dir[a];
    const Long4 swap = ta > tb;
    Double4 enter = swap ? tb : ta, exit = swap ? ta : tb;
    if (group.any_flat) {  // RayBox: a ray parallel to the slab meets it everywhere or nowhere
      const Long4 inside = (o >= lo[a]) & (o <= hi[a]), flat = group.flat[a];
      enter = flat ? (inside ? minus_inf : plus_inf) : enter;
      exit = flat ? (inside ? plus_inf : minus_inf) : exit;
    }
    near = near < enter ? enter : near;
    far = exit < far ? exit : far;
  }
  const Long4 meets = (near <= far) & (far >= 0);
  const Double4 t0 = meets ? (near < 0 ? none : near) : none, t1 = meets ? far : none;
  // FirstSampleAtOrAfter in each lane, from the guess ceil(t / Δt) (which its loops rarely correct;
  // for x >= 0 an integer below 2^52 rounds exactly when 2^52 is added, and every double from
  // 2^52 on is an integer).
  const Double4 big = none + 4503599627370496.0;
  const auto first_at_or_after = [&](const Double4& t, Double4* index) {
    const Double4 x = t * inv_step, rounded = (x + big) - big;
    Double4 i = x < big ? (rounded < x ? rounded + 1 : rounded) : x;
    for (Long4 up; LaneBits(up = i * step < t) != 0;) i = up ? i + 1 : i;
    for (Long4 down; LaneBits(down = (i > 0) & ((i - 1) * step >= t)) != 0;) i = down ? i - 1 : i;
    *index = i;
  };
  Double4 i0, i1;
  first_at_or_after(t0, &i0);
  first_at_or_after(t1, &i1);
  int lanes = live & LaneBits(meets & (i0 < i1));
  for (int r = 0; r < 4; ++r) {
    (*first)[r] = static_cast<int64_t>(i0[r]);
    (*end)[r] = static_cast<int64_t>(i1[r]);
  }
  return lanes;
}

}  // namespace

void DvrRayGroup::SetRays(const std::array<Ray, 4>& rays_in) {
  any_flat = false;
  for (int r = 0; r < 4; ++r) {
    const Ray& ray = rays_in[r];
    rays[r] = &ray;
    for (int a = 0; a < 3; ++a) {
      origin[a][r] = ray.origin[a];
      dir[a][r] = ray.dir[a];
      inv_dir[a][r] = ray.inv_dir[a];
      flat[a][r] = ray.dir[a] == 0 ? -1 : 0;
      any_flat |= ray.dir[a] == 0;
    }
  }
}

Status DvrTracer::TraceGroupBlock(uint32_t id, DvrBlockMemo* memo, DvrRayGroup* group) const {
  std::array<int64_t, 3> origin;
  std::array<int, 3> cells;
  BlockBox(id, &origin, &cells);
  const Vec3 lo = ToVec(origin), hi = lo + Vec3{double(cells[0]), double(cells[1]), double(cells[2])};
  int live = 0;  // the rays not done
  for (int r = 0; r < 4; ++r) {
    if (!((group->lanes >> r) & 1) || group->states[r].done) continue;
    ++group->work[r].traversal_steps;
    live |= 1 << r;
  }
  std::array<int64_t, 4> first, end;
  const int lanes = live == 0 ? 0 : GroupSpans(*group, live, lo, hi, frame_.step, inv_step_, &first, &end);
  if (lanes == 0) return Status::Ok();
  VOXSTORE_ASSIGN_OR_RETURN(const DvrBlockMemo::Slot* slot, MemoBlock(id, memo));
  if (slot->payload.visible_leaves == 0) return Status::Ok();
  WithClassifier([&](auto classify) { CompositeGroupSamples(*slot, lo, cells, first, end, lanes, group, classify); });
  return Status::Ok();
}

template <typename Classify>
VOXSTORE_CPU_CLONES
void DvrTracer::CompositeGroupSamples(const DvrBlockMemo::Slot& slot, const Vec3& o, const std::array<int, 3>& cells,
                                      const std::array<int64_t, 4>& first, const std::array<int64_t, 4>& end,
                                      int lanes, DvrRayGroup* group, Classify classify) const {
  const double step = frame_.step;
  const int side = side_, leaves = leaves_;
  const BlockSamples block(slot, side);
  // Where every leaf is visible (blocks inside a semi-transparent region), no lane looks its leaf up.
  const int leaf_count = leaves * leaves * leaves;
  const uint64_t every_leaf = leaf_count >= 64 ? ~uint64_t{0} : (uint64_t{1} << leaf_count) - 1;
  const bool every_leaf_visible = (block.visible & every_leaf) == every_leaf;
  // Sample indices from the earliest first to the latest end of the rays; lane r takes part in
  // [first[r], end[r]). Lane r's position at index i0, relative to the block's first vertex, is
  // exact; later ones step by Δt·dir_r in float, as in CompositeSamples.
  int64_t i0 = std::numeric_limits<int64_t>::max(), i1 = std::numeric_limits<int64_t>::min();
  for (int r = 0; r < 4; ++r) {
    if (!((lanes >> r) & 1)) continue;
    i0 = std::min(i0, first[r]);
    i1 = std::max(i1, end[r]);
  }
  // Per axis, lane r: ray r's position at index i0 relative to o, and its step.
  Float4 pos[3], delta[3];
  const Double4 t0 = Double4{} + static_cast<double>(i0) * step;
  for (int a = 0; a < 3; ++a) {
    pos[a] = __builtin_convertvector(group->origin[a] + group->dir[a] * t0 - o[a], Float4);
    delta[a] = __builtin_convertvector(group->dir[a] * step, Float4);
  }
  Int4 from{}, to{};  // lane r: [first[r], end[r]) − i0 (empty for other lanes)
  const int taking_part = lanes;
  for (int r = 0; r < 4; ++r) {
    if (!((lanes >> r) & 1)) continue;
    from[r] = static_cast<int>(first[r] - i0);
    to[r] = static_cast<int>(end[r] - i0);
  }
  GroupAccumulator<Classify::kSegments> sums(*group, lanes, i0, frame_);
  const bool shading = frame_.shading;
  const Float4 zero{}, last_cell[3] = {zero + static_cast<float>(cells[0] - 1), zero + static_cast<float>(cells[1] - 1),
                                       zero + static_cast<float>(cells[2] - 1)};
  for (int i = 0; i < i1 - i0 && lanes != 0; ++i) {
    // The cells as in CompositeSamples; lanes outside their span are clamped into the block too,
    // so that their (unused) corners are read from inside it.
    Float4 w[3];
    Int4 c[3];
    for (int a = 0; a < 3; ++a) {
      const Float4 p = pos[a] < zero ? zero : (pos[a] < last_cell[a] ? pos[a] : last_cell[a]);
      c[a] = __builtin_convertvector(p, Int4);
      w[a] = pos[a] - __builtin_convertvector(c[a], Float4);
      pos[a] += delta[a];
    }
    int active = LaneBits((i >= from) & (i < to)) & lanes;
    if (!every_leaf_visible) {
      const Int4 leaf = (c[0] >> 1) + leaves * ((c[1] >> 1) + leaves * (c[2] >> 1));
      int visible = 0;
      for (int r = 0; r < 4; ++r) visible |= static_cast<int>((block.visible >> leaf[r]) & 1) << r;
      active &= visible;
    }
    if (active == 0) continue;
    const Int4 base = c[0] + side * (c[1] + side * c[2]);
    Float4 cv[8], cg[8];
    GatherCorners(block.values, base, block.dy, block.dz, cv);
    const Float4 values = Trilinear(cv, w);
    Float4 gradients = zero;
    if (block.gradients) {
      GatherCorners(block.gradients, base, block.dy, block.dz, cg);
      gradients = Trilinear(cg, w);
    }
    Float4 rgba[4];  // finite in the other lanes (they composite nothing)
    if constexpr (Classify::kLanes) {
      classify.lanes(values, active, rgba);
    } else {
      rgba[0] = rgba[1] = rgba[2] = rgba[3] = zero;
      for (unsigned pending = static_cast<unsigned>(active); pending != 0; pending &= pending - 1) {
        const int r = std::countr_zero(pending);  // the next active lane
        rgba[r] = classify(values[r], gradients[r], sums.Follows(r, i), sums.last_value[r]);
      }
    }
    if (shading) {
      // Lane by lane for the lanes with α > 0; rgba and w are read by fixed lanes only, so that
      // they stay in registers when shading is off.
      const Float4 alpha = {rgba[0][3], rgba[1][3], rgba[2][3], rgba[3][3]};
      float light[4] = {1, 1, 1, 1}, wx[4], wy[4], wz[4];
      std::memcpy(wx, &w[0], sizeof wx);
      std::memcpy(wy, &w[1], sizeof wy);
      std::memcpy(wz, &w[2], sizeof wz);
      for (unsigned pending = active & LaneBits(alpha > 0); pending != 0; pending &= pending - 1) {
        const int r = std::countr_zero(pending);
        float corners[8];  // gathered again, so that cv stays in registers
        CornerValues(block.values + base[r], block.dy, block.dz, corners);
        light[r] = Headlight(corners, wx[r], wy[r], wz[r], group->rays[r]->dir);
      }
      for (int r = 0; r < 4; ++r) rgba[r] *= Float4{light[r], light[r], light[r], 1};
    }
    lanes &= ~sums.Add(i, active, values, rgba);
  }
  sums.Store(taking_part, group);
}

}  // namespace voxstore::render
