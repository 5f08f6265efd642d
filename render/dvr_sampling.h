// Internal to the DVR tracer (dvr_tracer.cc, dvr_group_tracer.cc): the per-sample pieces that
// the one-ray and the 2 × 2-group sampling loops share — trilinear interpolation of one cell or of
// four cells in Float4 lanes, the corner gather, headlight shading, a ray's running sums, the
// sample index at a distance, and the transfer function's model for a frame.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "render/dvr_tracer.h"
#include "render/float4.h"
#include "render/ray_cell_intersection.h"

namespace voxstore::render {
namespace dvr_internal {

inline constexpr double kAmbient = 0.2;

inline Vec3 ToVec(const std::array<int64_t, 3>& a) {
  return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}

// What the sampling loops read of a memoised block: its values and gradient magnitudes (null for
// 1D transfer functions), its visible-leaf mask and the strides of a block of `side` vertices per
// axis (pointer-sized, so that a corner's load is one addressing mode off the cell's first vertex).
struct BlockSamples {
  BlockSamples(const DvrBlockMemo::Slot& slot, int side)
      : visible(slot.payload.visible_leaves), values(slot.block->values.data()),
        gradients(slot.payload.gradient ? slot.payload.gradient->values.data() : nullptr), dy(side),
        dz(std::ptrdiff_t{side} * side) {}
  uint64_t visible;
  const float* values;
  const float* gradients;
  std::ptrdiff_t dy, dz;
};

// The eight corner values of the cell whose first vertex is p (corner k: bits x, y, z).
[[gnu::always_inline]] inline void CornerValues(const float* p, std::ptrdiff_t dy, std::ptrdiff_t dz, float c[8]) {
  const std::ptrdiff_t dyz = dy + dz;
  c[0] = p[0], c[1] = p[1], c[2] = p[dy], c[3] = p[dy + 1];
  c[4] = p[dz], c[5] = p[dz + 1], c[6] = p[dyz], c[7] = p[dyz + 1];
}

// The trilinear interpolant of the cell with corner values c (corner k: bits x, y, z) at weights
// w (lanes x, y, z): seven lerps in float (exact at the corners).
[[gnu::always_inline]] inline float Trilinear(const float* c, Float4 w) {
  auto lerp = [](float p, float q, float t) { return p + (q - p) * t; };
  const float y0 = lerp(lerp(c[0], c[1], w[0]), lerp(c[2], c[3], w[0]), w[1]);
  const float y1 = lerp(lerp(c[4], c[5], w[0]), lerp(c[6], c[7], w[0]), w[1]);
  return lerp(y0, y1, w[2]);
}

// corners[k] lane r: corner k of the cell whose first vertex is values[base[r]] (as CornerValues).
// A cell's x-neighbour corners are adjacent, so each lane loads them as one pair: per corner pair,
// four 8-byte loads and two shuffles instead of eight loads and six inserts.
[[gnu::always_inline]] inline void GatherCorners(const float* values, Int4 base, std::ptrdiff_t dy, std::ptrdiff_t dz,
                                                 Float4 corners[8]) {
  using Float2 = float __attribute__((vector_size(8)));
  const float* p[4] = {values + base[0], values + base[1], values + base[2], values + base[3]};
  const auto pair = [](const float* q) {
    Float2 v;
    std::memcpy(&v, q, sizeof v);
    return v;
  };
  const auto gather = [&](std::ptrdiff_t off, Float4* low, Float4* high) {
    const Float4 lanes01 = __builtin_shufflevector(pair(p[0] + off), pair(p[1] + off), 0, 1, 2, 3);
    const Float4 lanes23 = __builtin_shufflevector(pair(p[2] + off), pair(p[3] + off), 0, 1, 2, 3);
    *low = __builtin_shufflevector(lanes01, lanes23, 0, 2, 4, 6);
    *high = __builtin_shufflevector(lanes01, lanes23, 1, 3, 5, 7);
  };
  gather(0, &corners[0], &corners[1]);
  gather(dy, &corners[2], &corners[3]);
  gather(dz, &corners[4], &corners[5]);
  gather(dy + dz, &corners[6], &corners[7]);
}

// The trilinear interpolants of four cells with corner values c (corner k: bits x, y, z) at
// weights w (per axis): Trilinear's seven lerps in each lane.
[[gnu::always_inline]] inline Float4 Trilinear(const Float4 c[8], const Float4 w[3]) {
  auto lerp = [](Float4 p, Float4 q, Float4 t) { return p + (q - p) * t; };
  const Float4 y0 = lerp(lerp(c[0], c[1], w[0]), lerp(c[2], c[3], w[0]), w[1]);
  const Float4 y1 = lerp(lerp(c[4], c[5], w[0]), lerp(c[6], c[7], w[0]), w[1]);
  return lerp(y0, y1, w[2]);
}

// Headlight shading: ambient + diffuse·|n·d|, n the gradient of the cell's trilinear interpolant
// (corner values c) at weights w.
inline float Headlight(const float c[8], float wx, float wy, float wz, const Vec3& dir) {
  CellCorners cell;
  std::copy(c, c + 8, cell.v);
  const Vec3 n = TrilinearGradient(cell, {wx, wy, wz});
  const double len = Length(n);
  return static_cast<float>(kAmbient + (1 - kAmbient) * (len > 0 ? std::abs(Dot(n, dir)) / len : 1.0));
}

// A ray's DvrRayState in locals while a block's samples are composited (no stores through a
// pointer per sample). It keeps the transmittance T = 1 − A, so that the chain carried from sample
// to sample is one multiply, T·(1 − α); A >= ert ⟺ T <= 1 − ert. Lane 3 of rgb is unused.
// kSegments: the last composited sample's index and value are tracked (pre-integration reads them).
template <bool kSegments>
struct RayAccumulator {
  RayAccumulator(const DvrRayState& s, const DvrFrame& frame)
      : rgb{s.rgb[0], s.rgb[1], s.rgb[2], 0}, transmittance(1 - s.alpha), stop(1 - static_cast<float>(frame.ert)),
        last_value(s.last_value), first_t(s.first_t), step(frame.step), shading(frame.shading),
        last_index(s.last_index) {}

  // Whether sample n follows the last composited one (pre-integration's segment).
  bool Follows(int64_t n) const { return last_index == n - 1; }
  // Composites sample n of value v and colour rgba (α in lane 3), scaled by light() when shading;
  // true when the ray reached ert.
  template <typename Light>
  bool Add(int64_t n, float v, Float4 rgba, Light&& light) {
    if constexpr (kSegments) {
      last_index = n;
      last_value = v;
    }
    ++composited;
    const float alpha = rgba[3];
    if (!(alpha > 0)) return false;
    if (shading) rgba *= light();
    if (first_t == std::numeric_limits<double>::infinity()) first_t = static_cast<double>(n) * step;
    rgb += (transmittance * alpha) * rgba;
    transmittance *= 1 - alpha;
    done = transmittance <= stop;
    return done;
  }
  void Store(DvrRayState* s, DvrRayWork* work) const {
    for (int ch = 0; ch < 3; ++ch) s->rgb[ch] = rgb[ch];
    s->alpha = 1 - transmittance;
    s->first_t = first_t;
    s->last_index = last_index;
    s->last_value = last_value;
    s->done = done;
    work->composition_steps += composited;
  }

  Float4 rgb;
  float transmittance, stop, last_value;
  double first_t, step;
  bool shading, done = false;
  int64_t last_index, composited = 0;
};

// out[k] lane r = in[r] lane k.
[[gnu::always_inline]] inline void Transpose(const Float4 in[4], Float4 out[4]) {
  const Float4 lo01 = __builtin_shufflevector(in[0], in[1], 0, 4, 1, 5);
  const Float4 hi01 = __builtin_shufflevector(in[0], in[1], 2, 6, 3, 7);
  const Float4 lo23 = __builtin_shufflevector(in[2], in[3], 0, 4, 1, 5);
  const Float4 hi23 = __builtin_shufflevector(in[2], in[3], 2, 6, 3, 7);
  out[0] = __builtin_shufflevector(lo01, lo23, 0, 1, 4, 5);
  out[1] = __builtin_shufflevector(lo01, lo23, 2, 3, 6, 7);
  out[2] = __builtin_shufflevector(hi01, hi23, 0, 1, 4, 5);
  out[3] = __builtin_shufflevector(hi01, hi23, 2, 3, 6, 7);
}

// A ray state's colour and opacity, (r, g, b, A): 16 contiguous bytes, read and written as one Float4.
static_assert(offsetof(DvrRayState, alpha) == offsetof(DvrRayState, rgb) + 3 * sizeof(float));
inline const char* StateColour(const DvrRayState& s) { return reinterpret_cast<const char*>(&s) + offsetof(DvrRayState, rgb); }
inline char* StateColour(DvrRayState& s) { return reinterpret_cast<char*>(&s) + offsetof(DvrRayState, rgb); }

// The running sums of the four rays of a 2 × 2 group while a block's samples are composited, one
// lane per ray (RayAccumulator's sums, transposed): they stay in registers through the block and
// one sample index composites every active lane with a handful of vector operations.
template <bool kSegments>
struct GroupAccumulator {
  // Lanes `lanes` of group.states; first_index: the block's first sample index (the indices below
  // are relative to it).
  GroupAccumulator(const DvrRayGroup& group, int lanes, int64_t first_index, const DvrFrame& frame)
      : stop(Float4{} + (1 - static_cast<float>(frame.ert))), i0(first_index), step(frame.step) {
    Float4 colours[4], channels[4];  // lane r: ray r's (r, g, b, A); channel c: lane r of ray r
    for (int r = 0; r < 4; ++r) std::memcpy(&colours[r], StateColour(group.states[r]), sizeof(Float4));
    Transpose(colours, channels);
    red = channels[0], green = channels[1], blue = channels[2], transmittance = 1 - channels[3];
    for (int r = 0; r < 4; ++r) {
      const DvrRayState& s = group.states[r];
      first_t[r] = s.first_t;
      last_value[r] = s.last_value;
      // Relative to first_index (a lane may begin later than the block's first index).
      last[r] = s.last_index >= first_index - 1 ? static_cast<int>(s.last_index - first_index)
                                                : std::numeric_limits<int>::min();
      if (((lanes >> r) & 1) && s.first_t == std::numeric_limits<double>::infinity()) no_first |= 1 << r;
    }
  }

  // Whether lane r's sample at relative index i follows its last composited one.
  bool Follows(int r, int i) const { return last[r] == i - 1; }
  // Composites relative sample i of the lanes `active` (bit r), of values v and colours rgba[r]
  // (α in lane 3; finite in the other lanes); returns the lanes that reached ert.
  int Add(int i, int active, Float4 v, const Float4 rgba[4]) {
    const Int4 on = LanesOf(active);
    if constexpr (kSegments) {
      last = on ? (Int4{} + i) : last;
      last_value = on ? v : last_value;
    }
    composited -= on;
    Float4 c[4];  // lane r of channel c[k]: rgba[r][k]
    Transpose(rgba, c);
    const Int4 positive = on & (c[3] > 0);  // lanes with α <= 0 (or NaN) composite nothing
    const Float4 alpha = positive ? c[3] : Float4{};
    const Float4 weight = transmittance * alpha;
    red += weight * c[0];
    green += weight * c[1];
    blue += weight * c[2];
    transmittance *= 1 - alpha;
    if (const int first = LaneBits(positive) & no_first; first != 0) {
      for (int r = 0; r < 4; ++r) {
        if ((first >> r) & 1) first_t[r] = static_cast<double>(i0 + i) * step;
      }
      no_first &= ~first;
    }
    const int reached = LaneBits(positive & (transmittance <= stop));
    done |= reached;
    return reached;
  }
  // Writes the lanes `lanes` back to their rays' states and work.
  void Store(int lanes, DvrRayGroup* group) const {
    const Float4 channels[4] = {red, green, blue, 1 - transmittance};
    Float4 colours[4];
    Transpose(channels, colours);
    for (int r = 0; r < 4; ++r) {
      if (!((lanes >> r) & 1)) continue;
      DvrRayState* s = &group->states[r];
      std::memcpy(StateColour(*s), &colours[r], sizeof(Float4));
      s->first_t = first_t[r];
      if (kSegments && last[r] >= 0) {
        s->last_index = i0 + last[r];
        s->last_value = last_value[r];
      }
      s->done = (done >> r) & 1;
      group->work[r].composition_steps += composited[r];
    }
  }

  Float4 red, green, blue, transmittance, stop, last_value;
  Int4 last, composited{};
  std::array<double, 4> first_t;
  int no_first = 0, done = 0;
  int64_t i0;
  double step;
};

// The first sample index i >= 0 with i·Δt >= t (t >= 0), exactly as the products compare
// (inv_step = 1 / Δt gives the first guess; truncated rather than rounded up by std::ceil, a
// libm call on baseline x86-64, since the loops correct the guess either way).
inline int64_t FirstSampleAtOrAfter(double t, double step, double inv_step) {
  int64_t i = static_cast<int64_t>(t * inv_step);
  while (static_cast<double>(i) * step < t) ++i;
  while (i > 0 && static_cast<double>(i - 1) * step >= t) --i;
  return i;
}

// A sample's colour and α from (value, gradient magnitude, whether it follows the last composited
// sample, that sample's value); kSegments: it reads the last two (so the loops track them).
// kLanes: lanes(Float4 values, int lanes, Float4 rgba[4]) classifies four samples of values alone
// at once (rgba[r] for the lanes r in `lanes`, finite in the others).
template <bool Segments, typename Fn, typename LanesFn = std::nullptr_t>
struct Classifier {
  static constexpr bool kSegments = Segments;
  static constexpr bool kLanes = !std::is_same_v<LanesFn, std::nullptr_t>;
  Float4 operator()(float v, float g, bool follows, float previous) const { return fn(v, g, follows, previous); }
  Fn fn;
  LanesFn lanes = nullptr;
};

template <bool kSegments, typename Fn>
Classifier<kSegments, Fn> MakeClassifier(Fn fn) {
  return {fn};
}

template <typename Fn, typename LanesFn>
Classifier<false, Fn, LanesFn> MakeLanesClassifier(Fn fn, LanesFn lanes) {
  return {fn, lanes};
}

}  // namespace dvr_internal

template <typename Run>
void DvrTracer::WithClassifier(Run&& run) const {
  using dvr_internal::MakeClassifier;
  if (const PreintegratedTransferFunction* preintegrated = frame_.preintegrated) {
    const double step = frame_.step;
    run(MakeClassifier<true>([preintegrated, step](float v, float, bool follows, float previous) {
      float rgb[3];
      double alpha;
      preintegrated->Segment(follows ? previous : v, v, step, rgb, &alpha);
      return Float4{rgb[0], rgb[1], rgb[2], static_cast<float>(alpha)};
    }));
  } else if (samples_) {
    const StepSampleTable& table = *samples_;
    run(dvr_internal::MakeLanesClassifier([&table](float v, float, bool, float) { return table(v); },
                                          [&table](Float4 v, int lanes, Float4 rgba[4]) { table.Lanes(v, lanes, rgba); }));
  } else {
    const TransferFunction& tf = *frame_.tf;
    const StepAlphaTable& alpha = alpha_;
    run(MakeClassifier<false>([&tf, &alpha](float v, float g, bool, float) {
      const TfSample s = tf.Evaluate(v, g);
      return Float4{s.r, s.g, s.b, alpha(s.opacity)};
    }));
  }
}

}  // namespace voxstore::render
