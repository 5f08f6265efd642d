// NewBorrowedVolumeSource (voxstore/volume_source.h): slices copied out of caller-held memory.
#include <cstring>
#include <string>
#include <utility>

#include "voxstore/volume_source.h"

namespace voxstore {
namespace {

class BorrowedVolumeSource final : public VolumeSource {
 public:
  BorrowedVolumeSource(const VolumeInfo& info, const void* samples, std::string description)
      : info_(info), samples_(static_cast<const char*>(samples)), description_(std::move(description)) {}

  const VolumeInfo& info() const override { return info_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    if (z_begin < 0 || z_count < 0 || z_begin + z_count > info_.dims.z) {
      return Status::InvalidArgument(description_ + ": slices " + std::to_string(z_begin) + " +" +
                                     std::to_string(z_count) + " outside 0.." + std::to_string(info_.dims.z));
    }
    const int64_t slice = info_.SliceBytes();
    std::memcpy(out, samples_ + z_begin * slice, static_cast<size_t>(z_count * slice));
    return Status::Ok();
  }

  std::string Describe() const override { return description_; }

 private:
  VolumeInfo info_;
  const char* samples_;
  std::string description_;
};

}  // namespace

std::unique_ptr<VolumeSource> NewBorrowedVolumeSource(const VolumeInfo& info, const void* samples,
                                                      std::string description) {
  return std::make_unique<BorrowedVolumeSource>(info, samples, std::move(description));
}

}  // namespace voxstore
