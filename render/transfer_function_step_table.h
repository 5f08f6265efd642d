// StepSampleTable: the DVR sampler's point model for a 1D transfer function at step Δt — the
// colour and α = 1 − e^(−opacity·Δt) of each value — tabulated at kEntries + 1 values spread evenly
// over [first point, last point] (constant beyond them) and linearly interpolated, so a sample
// costs one look-up and a four-channel lerp instead of the segment search, the segment lerp and
// the α look-up (what VTK's fixed-point caster does with its colour and opacity tables). The table
// bins around a control point (where the function bends or steps, so a lerp of the bin's ends
// would be off by up to the step) evaluate the function exactly instead. So the colour is exact up
// to float rounding everywhere and α within Δσ²·Δt²/8 + 1e-7 (Δσ: the opacity change over one bin
// of width (last − first value) / kEntries); a value where the opacity is zero gets α = 0.
// Keeps a pointer to the transfer function, which must outlive the table. Immutable after
// construction; thread-safe.
#pragma once

#include <algorithm>
#include <cstdint>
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
    const float x = Position(v);
    const int k = static_cast<int>(x);
    if (exact_[k]) return Exact(v);
    const float w = x - static_cast<float>(k);
    const Entry& p = entries_[k];
    const Entry& q = entries_[k + 1];  // entries_[kEntries + 1] repeats entries_[kEntries]
    return {p.r + (q.r - p.r) * w, p.g + (q.g - p.g) * w, p.b + (q.b - p.b) * w, p.alpha + (q.alpha - p.alpha) * w};
  }

 private:
  // The table position of value v, in [0, kEntries].
  float Position(double v) const {
    return std::clamp(static_cast<float>((v - first_) * scale_), 0.f, static_cast<float>(kEntries));
  }
  Entry Exact(double v) const;

  const TransferFunction* tf_;
  float step_;
  double first_ = 0, scale_ = 0;  // scale_: entries per unit of value
  std::vector<Entry> entries_;
  std::vector<uint8_t> exact_;    // 1: bin k (entries k, k + 1) holds or borders a control point
};

}  // namespace voxstore::render
