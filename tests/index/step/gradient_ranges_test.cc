// The gradient-magnitude ranges an ingest records (index/step/gradient_ranges.h) against a brute
// force over the input volume (central differences on the global grid, one-sided at the border,
// each metacell's range over its real vertices): every sample type, metacell sizes 4, 8 and 16,
// partial metacells, the external path and partitioned stores; and the codec's checks.
#include "index/step/gradient_ranges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "index/step/partitioned_ingest.h"
#include "index/step/step_metacells.h"
#include "index/step/time_step_ingest.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::index {
namespace {

using testing::MemoryVolumeSource;

// Waves with noise, and a constant slab (zero gradient inside it) at z < 10.
MemoryVolumeSource MakeVolume(Dims dims, ScalarType type, double scale, uint32_t seed) {
  VolumeInfo info{dims, type};
  std::vector<char> bytes(info.TotalBytes());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(0, 1);
  VisitScalarType(type, [&]<typename T>() {
    T* v = reinterpret_cast<T*>(bytes.data());
    for (int64_t z = 0; z < dims.z; ++z)
      for (int64_t y = 0; y < dims.y; ++y)
        for (int64_t x = 0; x < dims.x; ++x) {
          const double f = 0.5 + 0.4 * std::sin(x * 0.5) * std::cos(y * 0.3 + z * 0.2) + 0.1 * noise(rng);
          *v++ = static_cast<T>(scale * (z < 10 ? 0.3 : f));
        }
  });
  return MemoryVolumeSource(info, std::move(bytes));
}

// Every metacell's range of |∇f| over its real vertices, from the whole volume.
std::vector<ValueRange> BruteRanges(const MemoryVolumeSource& volume, int m) {
  const VolumeInfo& info = volume.info();
  const Dims d = info.dims;
  std::vector<double> v(static_cast<size_t>(d.Voxels()));
  VisitScalarType(info.type, [&]<typename T>() {
    const T* p = reinterpret_cast<const T*>(volume.bytes().data());
    for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(p[i]);
  });
  auto at = [&](const int64_t q[3]) { return v[q[0] + d.x * (q[1] + d.y * q[2])]; };
  const MetacellGrid grid(d, m);
  std::vector<ValueRange> ranges(static_cast<size_t>(grid.total()));
  const int64_t n[3] = {d.x, d.y, d.z};
  for (uint32_t id = 0; id < ranges.size(); ++id) {
    const auto o = grid.Origin(id);
    const auto cells = grid.CellExtent(id);
    for (int64_t z = o[2]; z <= o[2] + cells[2]; ++z)
      for (int64_t y = o[1]; y <= o[1] + cells[1]; ++y)
        for (int64_t x = o[0]; x <= o[0] + cells[0]; ++x) {
          const int64_t p[3] = {x, y, z};
          double sum = 0;
          for (int a = 0; a < 3; ++a) {
            int64_t lo[3] = {x, y, z}, hi[3] = {x, y, z};
            lo[a] = std::max<int64_t>(p[a] - 1, 0);
            hi[a] = std::min<int64_t>(p[a] + 1, n[a] - 1);
            const double g = (at(hi) - at(lo)) / static_cast<double>(hi[a] - lo[a]);
            sum += g * g;
          }
          ranges[id].Extend(static_cast<float>(std::sqrt(sum)));
        }
  }
  return ranges;
}

void ExpectRangesOf(FileSystem* fs, const std::string& store, const MemoryVolumeSource& volume, int m,
                    const std::string& what) {
  auto step = OpenStepMetacells(fs, store, 0);
  ASSERT_TRUE(step.ok()) << what << ": " << step.status().message();
  const std::vector<ValueRange> want = BruteRanges(volume, m);
  ASSERT_EQ((*step)->gradient_ranges.size(), want.size()) << what;
  int wrong = 0;
  for (size_t id = 0; id < want.size(); ++id) {
    const ValueRange& got = (*step)->gradient_ranges[id];
    // Equal up to float rounding of the magnitudes.
    const float tolerance = 1e-6f * std::max(1.0f, want[id].vmax);
    if (std::abs(got.vmin - want[id].vmin) > tolerance || std::abs(got.vmax - want[id].vmax) > tolerance) {
      if (++wrong <= 3) {
        ADD_FAILURE() << what << " metacell " << id << ": (" << got.vmin << ", " << got.vmax << "), expected ("
                      << want[id].vmin << ", " << want[id].vmax << ")";
      }
    }
  }
  EXPECT_EQ(wrong, 0) << what;
}

TEST(GradientRangesTest, MatchBruteForceForEveryTypeAndMetacellSize) {
  const std::pair<ScalarType, double> types[] = {{ScalarType::kUint8, 255},
                                                 {ScalarType::kUint16, 60000},
                                                 {ScalarType::kInt16, -20000},
                                                 {ScalarType::kFloat32, 3.7}};
  for (const auto& [type, scale] : types) {
    for (int m : {4, 8, 16}) {
      auto fs = NewMemoryFileSystem();
      MemoryVolumeSource volume = MakeVolume({37, 42, 29}, type, scale, 3);
      IngestOptions options;
      options.metacell_size = m;
      ASSERT_TRUE(IngestTimeStep(fs.get(), "s", 0, &volume, options, nullptr).ok());
      ExpectRangesOf(fs.get(), "s", volume, m, std::string(ScalarTypeName(type)) + " m " + std::to_string(m));
    }
  }
}

TEST(GradientRangesTest, ExternalAndPartitionedIngestsRecordTheSame) {
  MemoryVolumeSource volume = MakeVolume({40, 44, 41}, ScalarType::kUint16, 9000, 5);
  {
    auto fs = NewMemoryFileSystem();
    IngestOptions options;
    options.memory_budget = IngestFixedMemoryBytes(volume.info(), 8) + kMinIngestRecordBytes;
    auto result = IngestTimeStep(fs.get(), "s", 0, &volume, options, nullptr);
    ASSERT_TRUE(result.ok()) << result.status().message();
    ASSERT_TRUE(result->external);
    ExpectRangesOf(fs.get(), "s", volume, 8, "external");
  }
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(IngestPartitionedTimeStep(fs.get(), "p", 0, &volume, IngestOptions{}, PartitionOptions{3, {}}, nullptr)
                  .ok());
  ExpectRangesOf(fs.get(), "p", volume, 8, "partitioned");
}

TEST(GradientRangesTest, CodecRoundTripsAndRejectsBadPayloads) {
  auto encode = [](const std::vector<ValueRange>& ranges) { return EncodeGradientRanges(ranges).value(); };
  const std::vector<ValueRange> ranges = {{0, 1.5f}, {2, 2}, {0.25f, 9}};
  auto back = DecodeGradientRanges(encode(ranges), 3, "g");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, ranges);
  auto wrong_count = DecodeGradientRanges(encode(ranges), 4, "g");
  ASSERT_FALSE(wrong_count.ok());
  EXPECT_EQ(wrong_count.status().message().rfind("g: ", 0), 0u) << wrong_count.status().message();
  EXPECT_FALSE(DecodeGradientRanges("not a zstd frame", 2, "g").ok());
  EXPECT_FALSE(DecodeGradientRanges(encode({{3, 1}}), 1, "g").ok());   // min > max
  EXPECT_FALSE(DecodeGradientRanges(encode({{-1, 1}}), 1, "g").ok());  // negative
  EXPECT_FALSE(DecodeGradientRanges(encode({{std::nanf(""), 1}}), 1, "g").ok());
}

}  // namespace
}  // namespace voxstore::index
