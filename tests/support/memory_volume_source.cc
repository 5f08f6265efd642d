#include "tests/support/memory_volume_source.h"

#include <cassert>
#include <cstring>
#include <string>
#include <utility>

namespace voxstore::testing {

MemoryVolumeSource::MemoryVolumeSource(VolumeInfo info, std::vector<char> bytes, std::string name)
    : info_(info), bytes_(std::move(bytes)), name_(std::move(name)), seen_(static_cast<size_t>(info.dims.z)) {
  assert(static_cast<int64_t>(bytes_.size()) == info_.TotalBytes());
}

Status MemoryVolumeSource::ReadSlices(int64_t z_begin, int64_t z_count, void* out) {
  if (z_begin < 0 || z_count < 0 || z_begin + z_count > info_.dims.z) {
    return Status::InvalidArgument(name_ + ": slices [" + std::to_string(z_begin) + ", " +
                                   std::to_string(z_begin + z_count) + ") outside [0, " +
                                   std::to_string(info_.dims.z) + ")");
  }
  const int64_t slice = info_.SliceBytes();
  std::memcpy(out, bytes_.data() + z_begin * slice, static_cast<size_t>(z_count * slice));
  for (int64_t z = z_begin; z < z_begin + z_count; ++z) {
    if (seen_[z]) ++slices_reread_;
    seen_[z] = true;
  }
  slices_read_ += z_count;
  return Status::Ok();
}

}  // namespace voxstore::testing
