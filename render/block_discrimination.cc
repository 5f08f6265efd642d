#include "render/block_discrimination.h"

#include <algorithm>
#include <cmath>

namespace voxstore::render {
namespace {

constexpr double kWiden = 1e-9;  // relative widening of each cell against rounding

}  // namespace

int BlockDiscrimination::Axis::Bin(double x) const {
  // A product with the reciprocal may round across a bin boundary, which the widened cells cover.
  const double f = (x - lo) * inv_width;
  if (!(f > 0)) return 0;  // also width 0 (inv_width 0)
  return f < last ? static_cast<int>(f) : bins - 1;  // truncation is floor for f > 0
}

BlockDiscrimination::BlockDiscrimination(const TransferFunction& tf, index::ValueRange value,
                                         index::ValueRange gradient, double epsilon, int value_bins,
                                         int gradient_bins) {
  auto make_axis = [](index::ValueRange r, int bins) {
    Axis a;
    if (!(r.vmin <= r.vmax)) r = {0, 0};  // an empty domain: one degenerate bin
    a.lo = r.vmin;
    a.bins = r.vmax > r.vmin ? std::max(1, bins) : 1;
    a.width = r.vmax > r.vmin ? (double(r.vmax) - r.vmin) / a.bins : 0.0;
    a.inv_width = a.width > 0 ? 1 / a.width : 0.0;
    a.last = a.bins - 1;
    return a;
  };
  v_ = make_axis(value, value_bins);
  g_ = tf.uses_gradient() ? make_axis(gradient, gradient_bins) : make_axis({0, 0}, 1);
  nv_ = v_.bins;
  ng_ = g_.bins;
  const size_t stride = static_cast<size_t>(ng_) + 1;
  visible_.assign((static_cast<size_t>(nv_) + 1) * stride, 0);
  solid_.assign(visible_.size(), 0);
  // Cell i of an axis, widened; a degenerate axis (width 0) is the single value lo.
  auto cell = [](const Axis& a, int i, double* c0, double* c1) {
    const double pad = kWiden * std::max({1.0, std::abs(a.lo), a.width * a.bins});
    *c0 = a.lo + i * a.width - pad;
    *c1 = a.lo + (i + 1) * a.width + pad;
  };
  for (int i = 0; i < nv_; ++i) {
    double v0, v1;
    cell(v_, i, &v0, &v1);
    for (int j = 0; j < ng_; ++j) {
      double g0, g1;
      cell(g_, j, &g0, &g1);
      if (!tf.uses_gradient()) g0 = g1 = 0;
      const size_t at = (i + 1) * stride + (j + 1);
      const int vis = tf.MaxOpacity(v0, v1, g0, g1) > epsilon ? 1 : 0;
      const int sol = tf.MinOpacityBound(v0, v1, g0, g1) > epsilon ? 1 : 0;
      visible_[at] = vis + visible_[at - stride] + visible_[at - 1] - visible_[at - stride - 1];
      solid_[at] = sol + solid_[at - stride] + solid_[at - 1] - solid_[at - stride - 1];
    }
  }
}

int64_t BlockDiscrimination::Count(const std::vector<int32_t>& t, int i0, int i1, int j0, int j1) const {
  const size_t stride = static_cast<size_t>(ng_) + 1;
  auto d = [&](int i, int j) { return int64_t{t[i * stride + j]}; };  // D at cell (i−1, j−1)
  return d(i1 + 1, j1 + 1) - d(i0, j1 + 1) - d(i1 + 1, j0) + d(i0, j0);
}

bool BlockDiscrimination::Cells(const index::ValueRange& value, const index::ValueRange& gradient, int* i0, int* i1,
                                int* j0, int* j1) const {
  if (!NonEmpty(value, gradient)) return false;
  *i0 = v_.Bin(value.vmin), *i1 = v_.Bin(value.vmax);
  *j0 = *j1 = 0;
  if (ng_ > 1) {
    *j0 = g_.Bin(gradient.vmin);
    *j1 = g_.Bin(gradient.vmax);
  }
  return true;
}

BlockClass BlockDiscrimination::Classify(const index::ValueRange& value, const index::ValueRange& gradient) const {
  int i0, i1, j0, j1;
  if (!Cells(value, gradient, &i0, &i1, &j0, &j1)) return BlockClass::kTransparent;
  if (Count(visible_, i0, i1, j0, j1) == 0) return BlockClass::kTransparent;
  const int64_t cells = int64_t{i1 - i0 + 1} * (j1 - j0 + 1);
  return Count(solid_, i0, i1, j0, j1) == cells ? BlockClass::kDiffuse : BlockClass::kSemiTransparent;
}

bool BlockDiscrimination::AllVisible(const index::ValueRange& value, const index::ValueRange& gradient) const {
  int i0, i1, j0, j1;
  return Cells(value, gradient, &i0, &i1, &j0, &j1) &&
         Count(visible_, i0, i1, j0, j1) == int64_t{i1 - i0 + 1} * (j1 - j0 + 1);
}

}  // namespace voxstore::render
