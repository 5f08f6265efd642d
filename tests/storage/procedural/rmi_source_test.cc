// The "rmi" kind: two constant fluids, a mixing zone that grows with time, the whole type range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include "storage/procedural/procedural_source.h"
#include "tests/storage/procedural/procedural_test_util.h"

namespace voxstore {
namespace {

using testing::ReadAll;
using testing::Spec;

constexpr Dims kDims{48, 48, 48};

// First and last z slice holding a value strictly between the two fluids (lo and hi).
std::pair<int64_t, int64_t> MixedSliceRange(const std::vector<uint8_t>& v, const Dims& d) {
  int64_t first = -1, last = -1;
  for (int64_t z = 0; z < d.z; ++z) {
    const auto begin = v.begin() + z * d.SliceVoxels(), end = begin + d.SliceVoxels();
    if (std::any_of(begin, end, [](uint8_t x) { return x != 0 && x != 255; })) {
      if (first < 0) first = z;
      last = z;
    }
  }
  return {first, last};
}

template <typename T>
void ExpectSpansTypeRange(ScalarType type, T lo, T hi) {
  const std::vector<T> v = ReadAll<T>(Spec("rmi", kDims, type, 3, 135));
  const auto [min, max] = std::minmax_element(v.begin(), v.end());
  EXPECT_EQ(*min, lo) << ScalarTypeName(type);
  EXPECT_EQ(*max, hi) << ScalarTypeName(type);
}

TEST(RmiSourceTest, ValuesSpanTheTypeRange) {
  ExpectSpansTypeRange<uint8_t>(ScalarType::kUint8, 0, 255);
  ExpectSpansTypeRange<uint16_t>(ScalarType::kUint16, 0, 65535);
  ExpectSpansTypeRange<int16_t>(ScalarType::kInt16, -32768, 32767);
  ExpectSpansTypeRange<float>(ScalarType::kFloat32, 0.0f, 1.0f);
}

TEST(RmiSourceTest, Uint8UsesNearlyEveryValue) {
  const std::vector<uint8_t> v = ReadAll<uint8_t>(Spec("rmi", kDims, ScalarType::kUint8, 3, 135));
  EXPECT_GE(std::set<uint8_t>(v.begin(), v.end()).size(), 250u);
}

TEST(RmiSourceTest, HeavyFluidBelowLightFluidAbove) {
  for (int t : {0, 135, 269}) {
    const std::vector<uint8_t> v = ReadAll<uint8_t>(Spec("rmi", kDims, ScalarType::kUint8, 5, t));
    const int64_t slice = kDims.SliceVoxels();
    EXPECT_TRUE(std::all_of(v.begin(), v.begin() + slice, [](uint8_t x) { return x == 255; })) << "t " << t;
    EXPECT_TRUE(std::all_of(v.end() - slice, v.end(), [](uint8_t x) { return x == 0; })) << "t " << t;
  }
}

TEST(RmiSourceTest, MixingZoneWidensWithTimestep) {
  int64_t previous = 0;
  for (int t : {0, 40, 90, 150, 210, 269}) {
    const auto [first, last] =
        MixedSliceRange(ReadAll<uint8_t>(Spec("rmi", kDims, ScalarType::kUint8, 11, t)), kDims);
    ASSERT_GE(first, 0) << "t " << t;
    const int64_t extent = last - first + 1;
    EXPECT_GT(extent, previous) << "t " << t;
    previous = extent;
  }
  EXPECT_GE(previous, kDims.z / 2);  // late in the run the zone fills most of the volume
}

TEST(RmiSourceTest, ConsecutiveTimestepsDiffer) {
  EXPECT_NE(ReadAll<uint8_t>(Spec("rmi", kDims, ScalarType::kUint8, 1, 100)),
            ReadAll<uint8_t>(Spec("rmi", kDims, ScalarType::kUint8, 1, 101)));
}

// Every isovalue crosses many cells: the field has no empty bands (DESIGN.md: active when
// vmin < λ <= vmax).
TEST(RmiSourceTest, EveryIsovalueHasActiveCells) {
  const std::vector<uint8_t> v = ReadAll<uint8_t>(Spec("rmi", kDims, ScalarType::kUint8, 2, 200));
  const Dims& d = kDims;
  auto at = [&](int64_t x, int64_t y, int64_t z) { return v[(z * d.y + y) * d.x + x]; };
  std::vector<int64_t> active(256, 0);
  for (int64_t z = 0; z + 1 < d.z; ++z) {
    for (int64_t y = 0; y + 1 < d.y; ++y) {
      for (int64_t x = 0; x + 1 < d.x; ++x) {
        uint8_t lo = 255, hi = 0;
        for (int c = 0; c < 8; ++c) {
          const uint8_t s = at(x + (c & 1), y + ((c >> 1) & 1), z + (c >> 2));
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        for (int iso = lo + 1; iso <= hi; ++iso) ++active[iso];
      }
    }
  }
  const int64_t cells = (d.x - 1) * (d.y - 1) * (d.z - 1);
  for (int iso = 1; iso <= 255; ++iso) EXPECT_GT(active[iso], cells / 200) << "isovalue " << iso;
}

// As in the real data (§4.7.3), the pure fluids make a large share of the metacells constant.
TEST(RmiSourceTest, AboutHalfTheMetacellsAreConstant) {
  const Dims d{65, 65, 65};
  const std::vector<uint8_t> v = ReadAll<uint8_t>(Spec("rmi", d, ScalarType::kUint8, 1, 250));
  int constant = 0, total = 0;
  for (int64_t c = 0; c < 8; ++c) {
    for (int64_t b = 0; b < 8; ++b) {
      for (int64_t a = 0; a < 8; ++a) {
        std::set<uint8_t> values;
        for (int64_t z = 8 * c; z <= 8 * c + 8; ++z)
          for (int64_t y = 8 * b; y <= 8 * b + 8; ++y)
            for (int64_t x = 8 * a; x <= 8 * a + 8; ++x) values.insert(v[(z * d.y + y) * d.x + x]);
        constant += values.size() == 1;
        ++total;
      }
    }
  }
  EXPECT_GT(constant, total / 4);
  EXPECT_LT(constant, 3 * total / 4);
}

}  // namespace
}  // namespace voxstore
