#include "render/transfer_function_step_table.h"

#include <cmath>

namespace voxstore::render {

StepSampleTable::StepSampleTable(const TransferFunction& tf, float step)
    : tf_(&tf), step_(step), entries_(kEntries + 2), exact_(kEntries + 1, 0) {
  const std::vector<TfPoint>& points = tf.points();
  const double first = points.front().value, width = points.back().value - first;
  first_ = static_cast<float>(first);
  scale_ = width > 0 ? static_cast<float>(kEntries / width) : 0;
  for (int k = 0; k <= kEntries; ++k) entries_[k] = Exact(first + width * k / kEntries);
  entries_[kEntries + 1] = entries_[kEntries];
  // Below the first and beyond the last point the function is constant, so only the points after
  // the first and before the last (and a step at either end) bend it inside the table's span.
  for (size_t p = 1; p < points.size(); ++p) {
    if (p == points.size() - 1 && points[p - 1].value < points[p].value) break;
    const int k = static_cast<int>(Position(static_cast<float>(points[p].value)));
    for (int j = std::max(k - 1, 0); j <= std::min(k + 1, kEntries); ++j) exact_[j] = 1;
  }
}

Float4 StepSampleTable::Exact(double v) const {
  const TfSample s = tf_->Evaluate1D(v);
  return Float4{s.r, s.g, s.b, static_cast<float>(-std::expm1(-static_cast<double>(s.opacity) * step_))};
}

}  // namespace voxstore::render
