#include "render/transfer_function.h"

#include <algorithm>
#include <cmath>

namespace voxstore::render {
namespace {

constexpr size_t kSegmentBins = 1024;

// Normalised Gaussian falloff in [0, 1] for squared distance r2 (in standard deviations).
double Falloff(double r2) {
  static const double floor_value = std::exp(-0.5 * kGaussianCutoff * kGaussianCutoff);
  return std::max(0.0, (std::exp(-0.5 * r2) - floor_value) / (1 - floor_value));
}

double WidgetOpacity(const TfWidget& w, double v, double g) {
  if (w.kind == TfWidget::Kind::kBox) {
    return (v >= w.lo[0] && v <= w.hi[0] && g >= w.lo[1] && g <= w.hi[1]) ? w.opacity : 0.0;
  }
  const double dv = (v - w.center[0]) / w.width[0], dg = (g - w.center[1]) / w.width[1];
  return w.opacity * Falloff(dv * dv + dg * dg);
}

// Squared normalised distance from the Gaussian's centre to the nearest (far = false) or farthest
// point of the rectangle.
double RectDistance2(const TfWidget& w, const double lo[2], const double hi[2], bool far) {
  double r2 = 0;
  for (int a = 0; a < 2; ++a) {
    const double c = w.center[a];
    const double d = far ? std::max(std::abs(lo[a] - c), std::abs(hi[a] - c))
                         : (c < lo[a] ? lo[a] - c : c > hi[a] ? c - hi[a] : 0.0);
    r2 += (d / w.width[a]) * (d / w.width[a]);
  }
  return r2;
}

}  // namespace

TransferFunction TransferFunction::OneD(std::vector<TfPoint> points) {
  TransferFunction tf;
  tf.points_ = std::move(points);
  const std::vector<TfPoint>& p = tf.points_;
  if (p.empty()) return tf;
  tf.segments_.resize(p.size() + 1);
  tf.segments_.front() = {p.front().value, 0, p.front().sample, {}};
  tf.segments_.back() = {p.back().value, 0, p.back().sample, {}};
  for (size_t k = 1; k < p.size(); ++k) {
    const TfSample& a = p[k - 1].sample;
    const TfSample& b = p[k].sample;
    // Equal values (a step) leave a segment that the look-up never returns.
    const double width = p[k].value - p[k - 1].value;
    tf.segments_[k] = {p[k - 1].value, width > 0 ? 1 / width : 0, a,
                       {b.r - a.r, b.g - a.g, b.b - a.b, b.opacity - a.opacity}};
  }
  if (!(p.back().value > p.front().value)) return tf;  // Evaluate never searches
  const double first = p.front().value, range = p.back().value - first;
  tf.bin_scale_ = kSegmentBins / range;
  tf.segment_at_bin_.resize(kSegmentBins);
  size_t hi = 1;
  for (size_t bin = 0; bin < kSegmentBins; ++bin) {
    const double start = first + range * static_cast<double>(bin) / kSegmentBins;
    while (hi + 1 < p.size() && !(start < p[hi].value)) ++hi;
    tf.segment_at_bin_[bin] = static_cast<uint32_t>(hi);
  }
  return tf;
}

TransferFunction TransferFunction::TwoD(std::vector<TfWidget> widgets) {
  TransferFunction tf;
  tf.two_d_ = true;
  tf.widgets_ = std::move(widgets);
  return tf;
}

TfSample TransferFunction::Evaluate2D(double v, double g) const {
  double max_opacity = 0, weight = 0, rgb[3] = {0, 0, 0};
  for (const TfWidget& w : widgets_) {
    const double o = WidgetOpacity(w, v, g);
    if (o <= 0) continue;
    max_opacity = std::max(max_opacity, o);
    weight += o;
    for (int c = 0; c < 3; ++c) rgb[c] += o * w.color[c];
  }
  if (weight <= 0) return {};
  return {static_cast<float>(rgb[0] / weight), static_cast<float>(rgb[1] / weight),
          static_cast<float>(rgb[2] / weight), static_cast<float>(max_opacity)};
}

float TransferFunction::PeakOpacity() const {
  float peak = 0;
  for (const TfPoint& p : points_) peak = std::max(peak, p.sample.opacity);
  for (const TfWidget& w : widgets_) peak = std::max(peak, w.opacity);
  return peak;
}

StepAlphaTable::StepAlphaTable(float peak, float step)
    : step_(step), scale_(peak > 0 ? kEntries / peak : 0.f), alpha_(kEntries + 1) {
  for (int k = 0; k <= kEntries; ++k) {
    alpha_[k] = static_cast<float>(-std::expm1(-static_cast<double>(peak) * k / kEntries * step));
  }
}

float StepAlphaTable::Exact(float opacity) const {
  return static_cast<float>(-std::expm1(-static_cast<double>(opacity) * step_));
}

double TransferFunction::MaxOpacity(double v0, double v1, double g0, double g1) const {
  if (!two_d_) {
    double m = std::max(Evaluate(v0, 0).opacity, Evaluate(v1, 0).opacity);
    for (const TfPoint& p : points_) {
      if (p.value > v0 && p.value < v1) m = std::max(m, static_cast<double>(p.sample.opacity));
    }
    return m;
  }
  const double lo[2] = {v0, g0}, hi[2] = {v1, g1};
  double m = 0;
  for (const TfWidget& w : widgets_) {
    if (w.kind == TfWidget::Kind::kBox) {
      if (v1 >= w.lo[0] && v0 <= w.hi[0] && g1 >= w.lo[1] && g0 <= w.hi[1]) m = std::max(m, double(w.opacity));
    } else {
      m = std::max(m, w.opacity * Falloff(RectDistance2(w, lo, hi, false)));
    }
  }
  return m;
}

double TransferFunction::MinOpacityBound(double v0, double v1, double g0, double g1) const {
  if (!two_d_) {
    double m = std::min(Evaluate(v0, 0).opacity, Evaluate(v1, 0).opacity);
    for (const TfPoint& p : points_) {
      if (p.value > v0 && p.value < v1) m = std::min(m, static_cast<double>(p.sample.opacity));
    }
    return m;
  }
  // The opacity is the largest widget opacity, so the best widget minimum bounds it from below.
  const double lo[2] = {v0, g0}, hi[2] = {v1, g1};
  double m = 0;
  for (const TfWidget& w : widgets_) {
    if (w.kind == TfWidget::Kind::kBox) {
      if (v0 >= w.lo[0] && v1 <= w.hi[0] && g0 >= w.lo[1] && g1 <= w.hi[1]) m = std::max(m, double(w.opacity));
    } else {
      m = std::max(m, w.opacity * Falloff(RectDistance2(w, lo, hi, true)));
    }
  }
  return m;
}

}  // namespace voxstore::render
