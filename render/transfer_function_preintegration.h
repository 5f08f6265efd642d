// PreintegratedTransferFunction: pre-integration of a 1D transfer function (dissertation §2.2.5,
// eq. 2.4; Engel et al. 2001) for DVR with --preintegrate.
//
// A ray segment of length Δt whose value goes linearly from f_a (front) to f_b (back) gets
// α = 1 − exp(−Δt·(T(f_b) − T(f_a)) / (f_b − f_a)) with T(f) = ∫ τ, and the opacity-weighted mean
// colour (K(f_b) − K(f_a)) / (T(f_b) − T(f_a)) with K(f) = ∫ τ·c; for f_a = f_b this is exactly the
// point-sampled model. T and K are tabulated (trapezoid rule) over [lo, hi], which must hold every
// value the volume takes. Immutable after construction; thread-safe.
#pragma once

#include <vector>

#include "render/transfer_function.h"

namespace voxstore::render {

class PreintegratedTransferFunction {
 public:
  // REQUIRES: !tf.two_d(), lo <= hi, entries >= 2.
  PreintegratedTransferFunction(const TransferFunction& tf, double lo, double hi, int entries = 4096);

  // Colour and α of a segment of length `step` from value fa to value fb.
  void Segment(double fa, double fb, double step, float rgb[3], double* alpha) const;

 private:
  // Tabulated integral `table` at value f (linear between entries, clamped to [lo, hi]).
  double Integral(const std::vector<double>& table, double f) const;

  const TransferFunction& tf_;
  double lo_, spacing_;
  std::vector<double> t_;     // T(f) per entry
  std::vector<double> k_[3];  // K(f) per colour channel
};

}  // namespace voxstore::render
