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

#include "render/float4.h"
#include "render/transfer_function.h"

namespace voxstore::render {

class StepSampleTable {
 public:
  static constexpr int kEntries = 8192;

  // `tf` is a 1D transfer function with at least one point.
  StepSampleTable(const TransferFunction& tf, float step);

  // (r, g, b, α) at value v.
  Float4 operator()(float v) const {
    const float x = Position(v);
    const int k = static_cast<int>(x);
    if (exact_[k]) return Exact(v);
    const Float4 p = entries_[k];
    const Float4 q = entries_[k + 1];  // entries_[kEntries + 1] repeats entries_[kEntries]
    return p + (q - p) * (x - static_cast<float>(k));
  }
  // out[r] = (*this)(v[r]) for the lanes r in `lanes` (bit r), with the positions of the four lanes
  // in vector operations; the other lanes' out is a finite colour of no meaning.
  void Lanes(Float4 v, int lanes, Float4 out[4]) const {
    const Float4 zero{}, last = zero + static_cast<float>(kEntries), scaled = (v - first_) * scale_;
    const Float4 x = scaled < zero ? zero : (last < scaled ? last : scaled);  // Position's clamp
    const Int4 k = __builtin_convertvector(x, Int4);
    const Float4 t = x - __builtin_convertvector(k, Float4);
    const Float4* entries = entries_.data();  // loaded once: the stores to out might alias the vector
    for (int r = 0; r < 4; ++r) {
      if (exact_[k[r]] && ((lanes >> r) & 1)) {
        out[r] = Exact(v[r]);
        continue;
      }
      const Float4 p = entries[k[r]];
      out[r] = p + (entries[k[r] + 1] - p) * t[r];
    }
  }

 private:
  // The table position of value v, in [0, kEntries].
  float Position(float v) const { return std::clamp((v - first_) * scale_, 0.f, static_cast<float>(kEntries)); }
  Float4 Exact(double v) const;

  const TransferFunction* tf_;
  float step_;
  float first_ = 0, scale_ = 0;  // scale_: entries per unit of value
  std::vector<Float4> entries_;
  std::vector<uint8_t> exact_;    // 1: bin k (entries k, k + 1) holds or borders a control point
};

}  // namespace voxstore::render
