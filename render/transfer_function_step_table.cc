#include "render/transfer_function_step_table.h"

#include <cmath>

namespace voxstore::render {

StepSampleTable::StepSampleTable(const TransferFunction& tf, float step) : entries_(kEntries + 2) {
  first_ = tf.points().front().value;
  const double width = tf.points().back().value - first_;
  scale_ = width > 0 ? kEntries / width : 0;
  for (int k = 0; k <= kEntries; ++k) {
    const TfSample s = tf.Evaluate1D(first_ + width * k / kEntries);
    entries_[k] = {s.r, s.g, s.b, static_cast<float>(-std::expm1(-static_cast<double>(s.opacity) * step))};
  }
  entries_[kEntries + 1] = entries_[kEntries];
}

}  // namespace voxstore::render
