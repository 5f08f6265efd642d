// MemoryVolumeSource: a VolumeSource over bytes held in memory, for tests of everything that
// consumes volumes (encoders, ingest, queries, renderers) without touching files.
//
// Owns a copy of the samples (native-endian, x fastest, then y, then z) and counts the slices it
// hands out, so tests can assert that a consumer reads each slice once.
// Thread safety: like every VolumeSource, one reader at a time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voxstore/volume_source.h"

namespace voxstore::testing {

class MemoryVolumeSource final : public VolumeSource {
 public:
  // REQUIRES: bytes.size() == info.TotalBytes().
  MemoryVolumeSource(VolumeInfo info, std::vector<char> bytes, std::string name = "memory volume");

  // Typed convenience: samples.size() == info.dims.Voxels(); info.type must match T.
  template <typename T>
  static MemoryVolumeSource FromSamples(VolumeInfo info, const std::vector<T>& samples) {
    const char* p = reinterpret_cast<const char*>(samples.data());
    return MemoryVolumeSource(info, std::vector<char>(p, p + samples.size() * sizeof(T)));
  }

  const VolumeInfo& info() const override { return info_; }
  // Fails with InvalidArgument when the range is outside the volume.
  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override;
  std::string Describe() const override { return name_; }

  const std::vector<char>& bytes() const { return bytes_; }
  // Slices handed out so far, counted with multiplicity.
  int64_t slices_read() const { return slices_read_; }
  // Slices handed out more than once.
  int64_t slices_reread() const { return slices_reread_; }

 private:
  VolumeInfo info_;
  std::vector<char> bytes_;
  std::string name_;
  std::vector<bool> seen_;
  int64_t slices_read_ = 0;
  int64_t slices_reread_ = 0;
};

}  // namespace voxstore::testing
