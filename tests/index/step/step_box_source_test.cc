// Reading boxes back from a store (index/step/step_box_source.h) against the input volume itself:
// every box, at the faces and corners, single slices, the whole volume, for every sample type,
// metacell size, constant regions (values that only the metacell map holds) and partitioned stores.
#include "index/step/step_box_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "index/step/partitioned_ingest.h"
#include "index/step/time_step_ingest.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::index {
namespace {

using testing::MemoryVolumeSource;

// Smooth structure with noise, and two constant slabs of different values.
MemoryVolumeSource MakeVolume(Dims dims, ScalarType type, uint32_t seed) {
  VolumeInfo info{dims, type};
  std::vector<char> bytes(info.TotalBytes());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(0, 1);
  VisitScalarType(type, [&]<typename T>() {
    T* v = reinterpret_cast<T*>(bytes.data());
    const double hi = type == ScalarType::kFloat32 ? 1.0 : (type == ScalarType::kUint8 ? 255 : 3000);
    for (int64_t z = 0; z < dims.z; ++z)
      for (int64_t y = 0; y < dims.y; ++y)
        for (int64_t x = 0; x < dims.x; ++x) {
          const double f = 0.5 + 0.4 * std::sin(x * 0.3) * std::cos(y * 0.2 + z * 0.1) + 0.1 * noise(rng);
          *v++ = static_cast<T>(z < 12 ? 0.25 * hi : y > 30 ? 0.75 * hi : f * hi);
        }
  });
  return MemoryVolumeSource(info, std::move(bytes));
}

// The box of `volume` by brute force.
std::vector<char> Crop(const MemoryVolumeSource& volume, const VoxelBox& box) {
  const VolumeInfo& info = volume.info();
  const size_t sample = ScalarSize(info.type);
  std::vector<char> out;
  for (int64_t z = box.lo[2]; z < box.hi[2]; ++z)
    for (int64_t y = box.lo[1]; y < box.hi[1]; ++y) {
      const char* row = volume.bytes().data() + ((z * info.dims.y + y) * info.dims.x + box.lo[0]) * sample;
      out.insert(out.end(), row, row + (box.hi[0] - box.lo[0]) * sample);
    }
  return out;
}

std::vector<VoxelBox> TestBoxes(Dims d, uint32_t seed) {
  std::vector<VoxelBox> boxes = {{{0, 0, 0}, {d.x, d.y, d.z}},
                                 {{d.x - 1, d.y - 1, d.z - 1}, {d.x, d.y, d.z}},
                                 {{0, 0, 10}, {d.x, d.y, 11}},
                                 {{7, 8, 9}, {9, 17, 25}}};
  std::mt19937 rng(seed);
  for (int i = 0; i < 12; ++i) {
    VoxelBox b;
    const int64_t dims[3] = {d.x, d.y, d.z};
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::uniform_int_distribution<int64_t>(0, dims[a] - 1)(rng);
      b.hi[a] = std::uniform_int_distribution<int64_t>(b.lo[a] + 1, dims[a])(rng);
    }
    boxes.push_back(b);
  }
  return boxes;
}

void ExpectBoxesOf(FileSystem* fs, const std::string& store, const MemoryVolumeSource& volume) {
  auto step = OpenStepMetacells(fs, store, 0);
  ASSERT_TRUE(step.ok()) << step.status().message();
  std::shared_ptr<const StepMetacells> shared = std::move(*step);
  for (const VoxelBox& box : TestBoxes(volume.info().dims, 7)) {
    auto source = NewStepBoxSource(shared, box);
    ASSERT_TRUE(source.ok()) << source.status().message();
    const VolumeInfo& info = (*source)->info();
    ASSERT_EQ(info.dims, (Dims{box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]}));
    std::vector<char> got(info.TotalBytes());
    // Slab by slab, in uneven slabs that cut metacell layers.
    for (int64_t z = 0; z < info.dims.z; z += 5) {
      const int64_t n = std::min<int64_t>(5, info.dims.z - z);
      ASSERT_TRUE((*source)->ReadSlices(z, n, got.data() + z * info.SliceBytes()).ok());
    }
    EXPECT_TRUE(got == Crop(volume, box)) << store << " box " << box.lo[0] << "," << box.lo[1] << "," << box.lo[2]
                                         << ":" << box.hi[0] << "," << box.hi[1] << "," << box.hi[2];
  }
}

TEST(StepBoxSourceTest, GivesBackTheExactVoxelsOfEveryBox) {
  for (ScalarType type : {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16, ScalarType::kFloat32}) {
    for (int m : {4, 8, 16}) {
      auto fs = NewMemoryFileSystem();
      MemoryVolumeSource volume = MakeVolume({37, 42, 29}, type, 3);
      IngestOptions options;
      options.metacell_size = m;
      ASSERT_TRUE(IngestTimeStep(fs.get(), "s", 0, &volume, options, nullptr).ok());
      ExpectBoxesOf(fs.get(), "s", volume);
    }
  }
}

TEST(StepBoxSourceTest, GivesBackTheVoxelsOfAPartitionedStore) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource volume = MakeVolume({33, 40, 26}, ScalarType::kUint16, 5);
  ASSERT_TRUE(IngestPartitionedTimeStep(fs.get(), "p", 0, &volume, IngestOptions{}, PartitionOptions{3, {}}, nullptr)
                  .ok());
  ExpectBoxesOf(fs.get(), "p", volume);
}

TEST(StepBoxSourceTest, RefusesBadBoxesWithOneLine) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource volume = MakeVolume({20, 20, 20}, ScalarType::kUint8, 1);
  ASSERT_TRUE(IngestTimeStep(fs.get(), "s", 0, &volume, IngestOptions{}, nullptr).ok());
  auto step = OpenStepMetacells(fs.get(), "s", 0);
  ASSERT_TRUE(step.ok());
  std::shared_ptr<const StepMetacells> shared = std::move(*step);
  for (const std::string text : {"0,0,0:21,20,20", "5,0,0:5,20,20", "-1,0,0:2,2,2"}) {
    auto box = ParseVoxelBox(text);
    ASSERT_TRUE(box.ok()) << text;
    auto source = NewStepBoxSource(shared, *box);
    ASSERT_FALSE(source.ok()) << text;
    EXPECT_NE(source.status().message().find("expected 0 <= lo < hi <= 20x20x20"), std::string::npos)
        << source.status().message();
  }
  for (const std::string text : {"", "1,2,3", "1,2:3,4,5", "a,b,c:1,2,3", "1,2,3:4,5,6,7"}) {
    auto box = ParseVoxelBox(text);
    ASSERT_FALSE(box.ok()) << text;
    EXPECT_EQ(box.status().message(), "--box '" + text + "': expected x0,y0,z0:x1,y1,z1 (x1, y1, z1 excluded)");
  }
}

}  // namespace
}  // namespace voxstore::index
