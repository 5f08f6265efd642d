// TransferFunction: the optical properties of DVR (DESIGN.md, "Transfer functions"; dissertation
// §2.2.5): a map from (value v, gradient magnitude g) to a linear colour in [0, 1] and an opacity,
// the extinction per voxel of path length.
//
// Two kinds, parsed from JSON (render/README.md documents the format):
//   1D {"type":"1d","points":[[v,r,g,b,opacity],...]}: piecewise linear in v (points sorted by v,
//      equal v allowed for a step), constant beyond the first and last point; g is ignored. The
//      segment of v is found in O(1): a uniform table of bins over [first, last] holds the segment
//      at each bin's start, corrected by a compare or two, so the result is that of a linear search.
//   2D {"type":"2d","widgets":[...]}: box and Gaussian widgets over (v, g). The opacity is the
//      largest widget opacity at (v, g); the colour is the widgets' colours weighted by their
//      opacities (black where every widget is 0).
// Besides point evaluation it answers bounds over a rectangle [v0, v1] × [g0, g1] — the largest
// opacity (exact) and a lower bound of the smallest — which block discrimination (§6.1.2) builds on.
// Plain value type; const methods are thread-safe.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/status.h"

namespace voxstore::render {

struct TfSample {
  float r = 0, g = 0, b = 0;
  float opacity = 0;  // extinction per voxel of path length, >= 0
};

// A 1D control point.
struct TfPoint {
  double value = 0;
  TfSample sample;
};

// A 2D widget. kBox: opacity inside the closed rectangle value × gradient, 0 outside.
// kGaussian: opacity·max(0, (exp(−r²/2) − exp(−c²/2)) / (1 − exp(−c²/2))) with
// r² = ((v − cv)/σv)² + ((g − cg)/σg)² and c = kGaussianCutoff: a Gaussian bump that falls to
// exactly 0 at c standard deviations (so space far from it is truly transparent).
struct TfWidget {
  enum class Kind { kBox, kGaussian };
  Kind kind = Kind::kBox;
  double lo[2] = {0, 0}, hi[2] = {0, 0};           // box: (value, gradient) corners
  double center[2] = {0, 0}, width[2] = {1, 1};    // gaussian: centre and σ per axis
  float color[3] = {1, 1, 1};
  float opacity = 0;
};

inline constexpr double kGaussianCutoff = 3.0;

class TransferFunction {
 public:
  // `points` sorted by value (non-decreasing), as the JSON parser enforces.
  static TransferFunction OneD(std::vector<TfPoint> points);
  static TransferFunction TwoD(std::vector<TfWidget> widgets);

  bool two_d() const { return two_d_; }
  // Whether the result depends on the gradient magnitude (2D), so gradients must be computed.
  bool uses_gradient() const { return two_d_; }
  const std::vector<TfPoint>& points() const { return points_; }
  const std::vector<TfWidget>& widgets() const { return widgets_; }

  // Inline: the DVR sampler calls it for every sample; the 1D case is a bin look-up and a lerp.
  TfSample Evaluate(double v, double g) const {
    if (two_d_) return Evaluate2D(v, g);
    if (points_.empty()) return {};
    if (v <= points_.front().value) return points_.front().sample;
    if (v >= points_.back().value) return points_.back().sample;
    const size_t hi = SegmentEnd(v);
    const TfPoint& a = points_[hi - 1];
    const TfPoint& b = points_[hi];
    const double w = (v - a.value) / (b.value - a.value);
    auto mix = [w](float x, float y) { return static_cast<float>(x + (y - x) * w); };
    return {mix(a.sample.r, b.sample.r), mix(a.sample.g, b.sample.g), mix(a.sample.b, b.sample.b),
            mix(a.sample.opacity, b.sample.opacity)};
  }
  // The 1D function (two_d() false, points non-empty) in float arithmetic per sample, for the DVR
  // sampler: the segment of Evaluate (the same bin look-up), its lerp as base + delta·w with w
  // from a precomputed reciprocal width; within 1e-6 of Evaluate per channel.
  TfSample Evaluate1D(double v) const {
    const size_t k = v <= points_.front().value ? 0 : v >= points_.back().value ? points_.size() : SegmentEnd(v);
    const Segment& s = segments_[k];
    const float w = static_cast<float>((v - s.lo) * s.inv_width);
    return {s.base.r + s.delta.r * w, s.base.g + s.delta.g * w, s.base.b + s.delta.b * w,
            s.base.opacity + s.delta.opacity * w};
  }
  // The largest opacity anywhere (1D: of the points; 2D: of the widgets).
  float PeakOpacity() const;
  // Largest opacity over [v0, v1] × [g0, g1] (exact up to rounding).
  double MaxOpacity(double v0, double v1, double g0, double g1) const;
  // A lower bound of the smallest opacity over the rectangle (exact for 1D).
  double MinOpacityBound(double v0, double v1, double g0, double g1) const;

 private:
  TfSample Evaluate2D(double v, double g) const;
  // The first point with value > v (its predecessor has value <= v), for v strictly between the
  // first and the last point's value.
  size_t SegmentEnd(double v) const {
    const double x = (v - points_.front().value) * bin_scale_;  // >= 0
    size_t hi = segment_at_bin_[std::min(static_cast<size_t>(x), segment_at_bin_.size() - 1)];
    while (!(v < points_[hi].value)) ++hi;   // stops at the last point (v < its value)
    while (v < points_[hi - 1].value) --hi;  // stops at 1 (the first point's value < v)
    return hi;
  }

  // Segment k of Evaluate1D: k in [1, n) lerps points k − 1 and k; 0 and n are the constants below
  // the first and beyond the last point (inv_width 0).
  struct Segment {
    double lo = 0, inv_width = 0;
    TfSample base, delta;
  };

  bool two_d_ = false;
  std::vector<TfPoint> points_;
  std::vector<Segment> segments_;
  std::vector<uint32_t> segment_at_bin_;  // SegmentEnd at each bin's first value
  double bin_scale_ = 0;                  // bins per unit of value
  std::vector<TfWidget> widgets_;
};

// The opacity of a path of length `step` through extinction σ (per voxel), α = 1 − e^(−σ·step),
// for σ in [0, peak] from a table of kEntries + 1 exact values, linearly interpolated: within
// (peak / kEntries)²·step² / 8 + 1e-7 of the exact value; beyond peak computed exactly. The DVR
// sampler's per-sample correction (a look-up and a lerp instead of a libm exp). Immutable;
// thread-safe.
class StepAlphaTable {
 public:
  static constexpr int kEntries = 4096;

  StepAlphaTable(float peak, float step);
  float operator()(float opacity) const {
    const float x = opacity * scale_;
    if (!(x < static_cast<float>(kEntries))) return Exact(opacity);
    const int k = static_cast<int>(x);  // x >= 0
    return alpha_[k] + (alpha_[k + 1] - alpha_[k]) * (x - static_cast<float>(k));
  }

 private:
  float Exact(float opacity) const;

  float step_, scale_;  // scale_: entries per unit of opacity
  std::vector<float> alpha_;
};

// Parses the JSON text of a transfer function; errors are one line naming `what` (the file) and the
// field, e.g. "tf.json: widgets[2].center: expected 2 numbers".
Result<TransferFunction> ParseTransferFunctionJson(std::string_view json, const std::string& what);

// Built-in presets (render/README.md): "ct-bone", "ct-skin" (defined in HU, their values moved by
// `hounsfield_offset`, the sample value of 0 HU) and "rmi" (the uint8 Richtmyer–Meshkov mixing field).
std::vector<std::string> TransferFunctionPresetNames();
Result<TransferFunction> PresetTransferFunction(std::string_view name, double hounsfield_offset);

}  // namespace voxstore::render
