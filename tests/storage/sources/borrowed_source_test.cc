// NewBorrowedVolumeSource: reads slices out of the caller's memory, in place.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "voxstore/volume_source.h"

namespace voxstore {
namespace {

TEST(BorrowedVolumeSourceTest, ReadsTheSlicesAskedForFromTheCallersMemory) {
  VolumeInfo info;
  info.dims = {3, 2, 4};
  info.type = ScalarType::kUint16;
  std::vector<uint16_t> samples(24);
  std::iota(samples.begin(), samples.end(), uint16_t{100});
  auto source = NewBorrowedVolumeSource(info, samples.data(), "test buffer");
  EXPECT_EQ(source->Describe(), "test buffer");
  EXPECT_EQ(source->info().dims, info.dims);

  std::vector<uint16_t> out(12);
  ASSERT_TRUE(source->ReadSlices(1, 2, out.data()).ok());
  EXPECT_EQ(out, std::vector<uint16_t>(samples.begin() + 6, samples.begin() + 18));
  // Borrowed, not copied: a change of the caller's samples shows in the next read.
  samples[23] = 7;
  ASSERT_TRUE(source->ReadSlices(3, 1, out.data()).ok());
  EXPECT_EQ(out[5], 7);
}

TEST(BorrowedVolumeSourceTest, RefusesSlicesOutsideTheVolume) {
  VolumeInfo info;
  info.dims = {2, 2, 2};
  std::vector<uint8_t> samples(8), out(8);
  auto source = NewBorrowedVolumeSource(info, samples.data(), "tiny");
  const Status s = source->ReadSlices(1, 2, out.data());
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(), "tiny: slices 1 +2 outside 0..2");
}

}  // namespace
}  // namespace voxstore
