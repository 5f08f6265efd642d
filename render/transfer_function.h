// TransferFunction: the optical properties of DVR (DESIGN.md, "Transfer functions"; dissertation
// §2.2.5): a map from (value v, gradient magnitude g) to a linear colour in [0, 1] and an opacity,
// the extinction per voxel of path length.
//
// Two kinds, parsed from JSON (render/README.md documents the format):
//   1D {"type":"1d","points":[[v,r,g,b,opacity],...]}: piecewise linear in v (points sorted by v,
//      equal v allowed for a step), constant beyond the first and last point; g is ignored.
//   2D {"type":"2d","widgets":[...]}: box and Gaussian widgets over (v, g). The opacity is the
//      largest widget opacity at (v, g); the colour is the widgets' colours weighted by their
//      opacities (black where every widget is 0).
// Besides point evaluation it answers bounds over a rectangle [v0, v1] × [g0, g1] — the largest
// opacity (exact) and a lower bound of the smallest — which block discrimination (§6.1.2) builds on.
// Plain value type; const methods are thread-safe.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "storage/base/status.h"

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
  static TransferFunction OneD(std::vector<TfPoint> points);
  static TransferFunction TwoD(std::vector<TfWidget> widgets);

  bool two_d() const { return two_d_; }
  // Whether the result depends on the gradient magnitude (2D), so gradients must be computed.
  bool uses_gradient() const { return two_d_; }
  const std::vector<TfPoint>& points() const { return points_; }
  const std::vector<TfWidget>& widgets() const { return widgets_; }

  // Inline: the DVR sampler calls it for every sample; the 1D case is a short search and a lerp.
  TfSample Evaluate(double v, double g) const {
    if (two_d_) return Evaluate2D(v, g);
    if (points_.empty()) return {};
    if (v <= points_.front().value) return points_.front().sample;
    if (v >= points_.back().value) return points_.back().sample;
    size_t hi = 1;  // the first point with value > v; its predecessor has value <= v
    while (!(v < points_[hi].value)) ++hi;
    const TfPoint& a = points_[hi - 1];
    const TfPoint& b = points_[hi];
    const double w = (v - a.value) / (b.value - a.value);
    auto mix = [w](float x, float y) { return static_cast<float>(x + (y - x) * w); };
    return {mix(a.sample.r, b.sample.r), mix(a.sample.g, b.sample.g), mix(a.sample.b, b.sample.b),
            mix(a.sample.opacity, b.sample.opacity)};
  }
  // Largest opacity over [v0, v1] × [g0, g1] (exact up to rounding).
  double MaxOpacity(double v0, double v1, double g0, double g1) const;
  // A lower bound of the smallest opacity over the rectangle (exact for 1D).
  double MinOpacityBound(double v0, double v1, double g0, double g1) const;

 private:
  TfSample Evaluate2D(double v, double g) const;

  bool two_d_ = false;
  std::vector<TfPoint> points_;
  std::vector<TfWidget> widgets_;
};

// Parses the JSON text of a transfer function; errors are one line naming `what` (the file) and the
// field, e.g. "tf.json: widgets[2].center: expected 2 numbers".
Result<TransferFunction> ParseTransferFunctionJson(std::string_view json, const std::string& what);

// Built-in presets (render/README.md): "ct-bone", "ct-skin" (CT as value = HU + 1024, uint16) and
// "rmi" (the uint8 Richtmyer–Meshkov mixing field).
std::vector<std::string> TransferFunctionPresetNames();
Result<TransferFunction> PresetTransferFunction(std::string_view name);

}  // namespace voxstore::render
