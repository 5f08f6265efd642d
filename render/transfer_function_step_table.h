// StepSampleTable: the DVR sampler's point model for a 1D transfer function at step Δt — the
// colour and α = 1 − e^(−opacity·Δt) of each value — tabulated at kEntries + 1 values spread evenly
// over [first point, last point] (constant beyond them) and linearly interpolated, so a sample
// costs one look-up and a four-channel lerp instead of the segment search, the segment lerp and
// the α look-up (what VTK's fixed-point caster does with its colour and opacity tables).
// Accuracy: in a table bin inside one segment of the function the colour is exact up to float
// rounding and α is within Δσ²·Δt²/8 + 1e-7 (Δσ: the opacity change over the bin); in a bin that
// holds a control point the result is off by at most the function's change over that bin
// (bin width = (last − first value) / kEntries). Values where every table entry around is zero
// give α = 0 exactly. Immutable after construction; thread-safe.
#pragma once

#include <algorithm>
#include <vector>

#include "render/transfer_function.h"

namespace voxstore::render {

class StepSampleTable {
 public:
  static constexpr int kEntries = 8192;

  struct Entry {
    float r = 0, g = 0, b = 0, alpha = 0;
  };

  // `tf` is a 1D transfer function with at least one point.
  StepSampleTable(const TransferFunction& tf, float step);

  Entry operator()(double v) const {
    const float x = std::clamp(static_cast<float>((v - first_) * scale_), 0.f, static_cast<float>(kEntries));
    const int k = static_cast<int>(x);
    const float w = x - static_cast<float>(k);
    const Entry& p = entries_[k];
    const Entry& q = entries_[k + 1];  // entries_[kEntries + 1] repeats entries_[kEntries]
    return {p.r + (q.r - p.r) * w, p.g + (q.g - p.g) * w, p.b + (q.b - p.b) * w, p.alpha + (q.alpha - p.alpha) * w};
  }

 private:
  double first_ = 0, scale_ = 0;  // scale_: entries per unit of value
  std::vector<Entry> entries_;
};

}  // namespace voxstore::render
