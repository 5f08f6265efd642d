// Per-metacell gradient-magnitude ranges of a time step, computed by the ingest's first pass and
// stored in the step's `gradient_ranges` blob file (docs/store_format.md), so that DVR with a 2D
// transfer function classifies blocks (render/block_discrimination.h) without computing every
// block's gradients before its first frame.
//
// The gradient is render/gradient.h's: the central difference on the global grid per axis,
// one-sided at the volume's border, its magnitude rounded to float; a metacell's range is over its
// real vertices. The builder sees the records one metacell layer at a time (the encoder's order);
// the differences need one vertex beyond each face: along x and y the layer's neighbouring records
// hold it, along z the builder keeps the previous layer's records and one plane of the layer before,
// and finishes layer c when layer c + 1 arrives. A constant metacell whose face neighbours hold
// the same one value has the range (0, 0) without a look at its vertices.
// Memory: one layer of records and one nx·ny plane of floats, plus 8 bytes per metacell. Stored
// as one zstd frame whatever the store's compression: constant regions' ranges are runs of (0, 0).
// Thread safety: the builder is used from one thread (it spreads each layer over `threads`);
// the codec functions are pure.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "index/spatial/value_range.h"
#include "storage/metacell/metacell_grid.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"

namespace voxstore::index {

inline constexpr char kGradientRangesFileName[] = "gradient_ranges";
inline constexpr char kGradientRangesBlobKind[] = "gradrng";

// One axis' share of the gradient: (plus − minus) / span, 0 when span is 0 (span: how many of the
// two neighbours exist, the missing one replaced by the vertex itself).
inline double CentralDifference(double minus, double plus, int span) {
  return span > 0 ? (plus - minus) / static_cast<double>(span) : 0.0;
}
// |∇f| from the three differences, rounded to float as the gradient blocks hold it.
inline float MagnitudeOfSquare(double squared) { return static_cast<float>(std::sqrt(squared)); }
inline float GradientMagnitude(double dx, double dy, double dz) { return MagnitudeOfSquare(dx * dx + dy * dy + dz * dz); }

class GradientRangeBuilder {
 public:
  GradientRangeBuilder(const MetacellGrid& grid, ScalarType type, int threads);

  // Layer `layer`'s grid.counts().x·y records (ForEachMetacellLayer's order: every layer once,
  // increasing).
  Status AddLayer(int64_t layer, const char* records, size_t count);
  // After the last layer: every metacell's range, by id.
  Result<std::vector<ValueRange>> Finish();

  // Bytes the builder holds beyond the ranges.
  static uint64_t MemoryBytes(const MetacellGrid& grid, ScalarType type);

 private:
  // Computes the ranges of the layer held in prev_; `next` is the following layer (null: none).
  Status FinishLayer(const char* next);
  MetacellGrid grid_;
  ScalarType type_;
  int threads_;
  int64_t prev_layer_ = -1;   // the layer in prev_
  std::vector<char> prev_;    // its records
  std::vector<float> below_;  // the plane z = m·prev_layer_ − 1 (x fastest), when prev_layer_ > 0
  std::vector<ValueRange> below_ranges_;  // the (vmin, vmax) of the layer below prev_'s metacells
  std::vector<ValueRange> ranges_;
};

// Payload: one zstd frame holding f32 (min, max) per metacell, by id, little-endian; an empty range
// is (+inf, −inf).
Result<std::string> EncodeGradientRanges(const std::vector<ValueRange>& ranges);
// Parses a payload of `metacells` ranges (each empty or 0 <= min <= max); errors name `path`.
Result<std::vector<ValueRange>> DecodeGradientRanges(std::string_view payload, uint64_t metacells,
                                                     const std::string& path);

}  // namespace voxstore::index
