#include "render/gradient.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/block_source.h"
#include "tests/render/test_volumes.h"

namespace voxstore::render {
namespace {

constexpr size_t kUnlimited = size_t{1} << 40;

// Brute force on the global array: central differences, one-sided at the border.
double GradientAt(const std::vector<uint8_t>& v, Dims d, int64_t x, int64_t y, int64_t z) {
  const int64_t p[3] = {x, y, z}, n[3] = {d.x, d.y, d.z};
  auto at = [&](const int64_t q[3]) { return double(v[q[0] + d.x * (q[1] + d.y * q[2])]); };
  double sum = 0;
  for (int a = 0; a < 3; ++a) {
    int64_t lo[3] = {x, y, z}, hi[3] = {x, y, z};
    lo[a] = std::max<int64_t>(p[a] - 1, 0);
    hi[a] = std::min<int64_t>(p[a] + 1, n[a] - 1);
    const double g = (at(hi) - at(lo)) / double(hi[a] - lo[a]);
    sum += g * g;
  }
  return std::sqrt(sum);
}

TEST(DvrGradientTest, MagnitudesIgnoreBlockBoundaries) {
  const Dims dims{23, 18, 14};  // partial blocks for both sizes
  const std::vector<uint8_t> values = testing::WavyField(dims, 3);
  testing::ArrayVolumeSource<uint8_t> source(dims, values);
  auto fs = NewMemoryFileSystem();
  const int sizes[] = {4, 8};
  ASSERT_TRUE(BuildBlockDirectory(fs.get(), "vol", &source, sizes).ok());
  for (int b : sizes) {
    PagedVolume volume(OpenBlockDirectory(fs.get(), "vol", b).value(), kUnlimited);
    auto gradient = OpenGradientVolume(&volume, kUnlimited, 2);
    ASSERT_TRUE(gradient.ok()) << gradient.status().message();
    const BlockGrid& grid = volume.grid();
    index::ValueRange all;
    for (uint32_t id = 0; id < grid.total(); ++id) {
      auto block = (*gradient)->cache().Get(id);
      ASSERT_TRUE(block.ok());
      const auto o = grid.Origin(id);
      const auto cells = grid.CellExtent(id);
      index::ValueRange expected;
      for (int z = 0; z <= cells[2]; ++z)
        for (int y = 0; y <= cells[1]; ++y)
          for (int x = 0; x <= cells[0]; ++x) {
            const double g = GradientAt(values, dims, o[0] + x, o[1] + y, o[2] + z);
            ASSERT_NEAR((*block)->values[x + grid.side() * (y + grid.side() * z)], g, 1e-4)
                << "b " << b << " block " << id << " vertex " << x << "," << y << "," << z;
            expected.Extend(static_cast<float>(g));
          }
      EXPECT_NEAR((*gradient)->source().range(id).vmin, expected.vmin, 1e-4);
      EXPECT_NEAR((*gradient)->source().range(id).vmax, expected.vmax, 1e-4);
      all.Extend(expected);
    }
    // The BONO tree of the magnitudes has the value tree's shape and the global range at its root.
    EXPECT_EQ((*gradient)->bono().nodes().size(), volume.bono().nodes().size());
    EXPECT_NEAR((*gradient)->bono().root().range.vmax, all.vmax, 1e-4);
    EXPECT_EQ((*gradient)->bono().root().range.vmin, 0.0f);  // the constant slab
  }
}

}  // namespace
}  // namespace voxstore::render
