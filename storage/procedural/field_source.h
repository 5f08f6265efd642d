// FieldSource: the part every procedural kind shares (internal to storage/procedural). A kind
// only says how to compute one row of its unit field u ∈ [0, 1]; FieldSource hands rows out to
// all cores with ParallelFor and stores them as samples of the volume's type (the quantization
// rule of procedural_source.h).
//
// Thread safety: FillRow() is called concurrently for distinct rows and must not mutate the
// source; ReadSlices() is called by one caller at a time.
#pragma once

#include <cstdint>
#include <string>

#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/volume_source.h"

namespace voxstore::procedural {

class FieldSource : public VolumeSource {
 public:
  // `threads` as for ParallelFor (0 = all cores); `description` is what Describe() returns.
  FieldSource(VolumeInfo info, int threads, std::string description);

  const VolumeInfo& info() const final { return info_; }
  // Fails with InvalidArgument when [z_begin, z_begin + z_count) is not inside the volume.
  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) final;
  std::string Describe() const final { return description_; }

 protected:
  // Writes u(x, y, z) for x = 0 .. nx − 1 into row[x]. Values outside [0, 1] are clamped.
  virtual void FillRow(int64_t y, int64_t z, float* row) const = 0;

 private:
  VolumeInfo info_;
  int threads_;
  std::string description_;
};

// Stores unit values u[0..n) as samples of T (float: u; integers: round(lo + u·(hi − lo)), clamped).
template <typename T>
void QuantizeUnitRow(const float* u, int64_t n, T* out);

}  // namespace voxstore::procedural
