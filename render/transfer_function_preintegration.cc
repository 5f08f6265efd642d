#include "render/transfer_function_preintegration.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace voxstore::render {

PreintegratedTransferFunction::PreintegratedTransferFunction(const TransferFunction& tf, double lo, double hi,
                                                             int entries)
    : tf_(tf), lo_(lo), spacing_(hi > lo ? (hi - lo) / (entries - 1) : 1.0) {
  assert(!tf.two_d() && entries >= 2 && lo <= hi);
  t_.assign(static_cast<size_t>(entries), 0.0);
  for (auto& k : k_) k.assign(static_cast<size_t>(entries), 0.0);
  TfSample prev = tf.Evaluate(lo, 0);
  for (int i = 1; i < entries; ++i) {
    const TfSample s = tf.Evaluate(lo + i * spacing_, 0);
    t_[i] = t_[i - 1] + 0.5 * spacing_ * (prev.opacity + s.opacity);
    const float pc[3] = {prev.r, prev.g, prev.b}, sc[3] = {s.r, s.g, s.b};
    for (int c = 0; c < 3; ++c) {
      k_[c][i] = k_[c][i - 1] + 0.5 * spacing_ * (prev.opacity * pc[c] + s.opacity * sc[c]);
    }
    prev = s;
  }
}

double PreintegratedTransferFunction::Integral(const std::vector<double>& table, double f) const {
  const double x = std::clamp((f - lo_) / spacing_, 0.0, static_cast<double>(table.size() - 1));
  const size_t i = std::min(static_cast<size_t>(x), table.size() - 2);
  const double w = x - static_cast<double>(i);
  return table[i] + (table[i + 1] - table[i]) * w;
}

void PreintegratedTransferFunction::Segment(double fa, double fb, double step, float rgb[3], double* alpha) const {
  // Within one table entry the tabulated integral is linear: evaluate the point model instead.
  if (std::abs(fb - fa) < spacing_) {
    const TfSample s = tf_.Evaluate(0.5 * (fa + fb), 0);
    rgb[0] = s.r, rgb[1] = s.g, rgb[2] = s.b;
    *alpha = 1 - std::exp(-s.opacity * step);
    return;
  }
  const double dt = Integral(t_, fb) - Integral(t_, fa);
  *alpha = 1 - std::exp(-step * dt / (fb - fa));
  for (int c = 0; c < 3; ++c) {
    rgb[c] = dt != 0 ? static_cast<float>(std::clamp((Integral(k_[c], fb) - Integral(k_[c], fa)) / dt, 0.0, 1.0))
                     : 0.0f;
  }
}

}  // namespace voxstore::render
