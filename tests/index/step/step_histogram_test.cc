// The histogram an ingest records (index/step/step_histogram.h, Step::Histogram) against a brute
// count over the input volume with the bins voxstore/store.h documents: every sample type, metacell
// sizes 4, 8 and 16, partial metacells, constant regions, the in-memory and external paths,
// partitioned stores; and what a step without one (or with a damaged one) gives.
#include "index/step/step_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "index/step/partitioned_ingest.h"
#include "index/step/time_step_ingest.h"
#include "storage/store/blob_file.h"
#include "tests/support/memory_volume_source.h"
#include "voxstore/store.h"

namespace voxstore::index {
namespace {

using testing::MemoryVolumeSource;

// Noisy waves over [lo, hi], with constant slabs (metacells of one value) at z < 10 and y > 30.
MemoryVolumeSource MakeVolume(Dims dims, ScalarType type, double lo, double hi, uint32_t seed) {
  VolumeInfo info{dims, type};
  std::vector<char> bytes(info.TotalBytes());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(0, 1);
  VisitScalarType(type, [&]<typename T>() {
    T* v = reinterpret_cast<T*>(bytes.data());
    for (int64_t z = 0; z < dims.z; ++z)
      for (int64_t y = 0; y < dims.y; ++y)
        for (int64_t x = 0; x < dims.x; ++x) {
          const double f = 0.5 + 0.4 * std::sin(x * 0.3) * std::cos(y * 0.2 + z * 0.1) + 0.1 * noise(rng);
          const double u = z < 10 ? 0.25 : y > 30 ? 0.75 : f;
          *v++ = static_cast<T>(lo + u * (hi - lo));
        }
  });
  return MemoryVolumeSource(info, std::move(bytes));
}

// The documented histogram of the samples, counted directly.
StepHistogram BruteHistogram(const MemoryVolumeSource& volume) {
  const VolumeInfo& info = volume.info();
  std::vector<double> v(static_cast<size_t>(info.dims.Voxels()));
  VisitScalarType(info.type, [&]<typename T>() {
    const T* p = reinterpret_cast<const T*>(volume.bytes().data());
    for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(p[i]);
  });
  StepHistogram h;
  h.min = *std::min_element(v.begin(), v.end());
  h.max = *std::max_element(v.begin(), v.end());
  size_t bins = 1;
  if (info.type == ScalarType::kUint8) {
    h.bin_lo = 0, h.bin_width = 1, bins = 256;
  } else if (info.type == ScalarType::kFloat32) {
    h.bin_lo = h.min;
    if (h.max > h.min) h.bin_width = (h.max - h.min) / 4096, bins = 4096;
  } else {
    const double values = h.max - h.min + 1;
    h.bin_lo = h.min;
    h.bin_width = std::ceil(values / 4096);
    bins = static_cast<size_t>(std::ceil(values / h.bin_width));
  }
  h.counts.assign(bins, 0);
  for (double x : v) {
    const double i = h.bin_width > 0 ? std::floor((x - h.bin_lo) / h.bin_width) : 0;
    ++h.counts[std::min(bins - 1, static_cast<size_t>(i))];
  }
  return h;
}

Result<StepHistogram> RecordedHistogram(FileSystem* fs, const std::string& dir) {
  VOXSTORE_ASSIGN_OR_RETURN(auto store, Store::Open(dir, fs));
  VOXSTORE_ASSIGN_OR_RETURN(auto step, store->OpenStep(0));
  return step->Histogram();
}

void ExpectHistogramOf(FileSystem* fs, const std::string& dir, const MemoryVolumeSource& volume,
                       const std::string& what) {
  auto got = RecordedHistogram(fs, dir);
  ASSERT_TRUE(got.ok()) << what << ": " << got.status().message();
  const StepHistogram want = BruteHistogram(volume);
  EXPECT_EQ(got->total(), static_cast<uint64_t>(volume.info().dims.Voxels())) << what;
  EXPECT_EQ(got->min, want.min) << what;
  EXPECT_EQ(got->max, want.max) << what;
  EXPECT_EQ(got->bin_lo, want.bin_lo) << what;
  EXPECT_EQ(got->bin_width, want.bin_width) << what;
  EXPECT_TRUE(got->counts == want.counts) << what << ": " << got->counts.size() << " bins, expected "
                                          << want.counts.size();
}

struct TypeCase {
  ScalarType type;
  double lo, hi;
};
// 16-bit spans wider than 4096 values (several values per bin) and one narrower (one per value).
const TypeCase kTypes[] = {{ScalarType::kUint8, 0, 255},        {ScalarType::kUint16, 0, 60000},
                           {ScalarType::kUint16, 1000, 3000},   {ScalarType::kInt16, -20000, 20000},
                           {ScalarType::kFloat32, -2.5, 1e3}};

TEST(StepHistogramTest, CountsEveryVoxelOnceInTheDocumentedBins) {
  for (const TypeCase& t : kTypes) {
    for (int m : {4, 8, 16}) {
      auto fs = NewMemoryFileSystem();
      MemoryVolumeSource volume = MakeVolume({37, 42, 29}, t.type, t.lo, t.hi, 3);
      IngestOptions options;
      options.metacell_size = m;
      ASSERT_TRUE(IngestTimeStep(fs.get(), "s", 0, &volume, options, nullptr).ok());
      ExpectHistogramOf(fs.get(), "s", volume,
                        std::string(ScalarTypeName(t.type)) + " m " + std::to_string(m) + " hi " + std::to_string(t.hi));
    }
  }
}

TEST(StepHistogramTest, ExternalPathCountsTheSame) {
  for (const TypeCase& t : kTypes) {
    auto fs = NewMemoryFileSystem();
    MemoryVolumeSource volume = MakeVolume({40, 44, 41}, t.type, t.lo, t.hi, 5);
    IngestOptions options;
    options.memory_budget = IngestFixedMemoryBytes(volume.info(), 8) + kMinIngestRecordBytes;
    auto result = IngestTimeStep(fs.get(), "s", 0, &volume, options, nullptr);
    ASSERT_TRUE(result.ok()) << result.status().message();
    ASSERT_TRUE(result->external);
    ExpectHistogramOf(fs.get(), "s", volume, std::string("external ") + std::string(ScalarTypeName(t.type)));
  }
}

TEST(StepHistogramTest, PartitionedStoreRecordsTheWholeStep) {
  for (bool external : {false, true}) {
    auto fs = NewMemoryFileSystem();
    MemoryVolumeSource volume = MakeVolume({33, 40, 26}, ScalarType::kUint16, 0, 9000, 7);
    IngestOptions options;
    if (external) options.memory_budget = PartitionedIngestFixedMemoryBytes(volume.info(), 8) + kMinIngestRecordBytes;
    auto result = IngestPartitionedTimeStep(fs.get(), "p", 0, &volume, options, PartitionOptions{3, {}}, nullptr);
    ASSERT_TRUE(result.ok()) << result.status().message();
    ASSERT_EQ(result->external, external);
    ExpectHistogramOf(fs.get(), "p", volume, external ? "partitioned, external" : "partitioned");
  }
}

TEST(StepHistogramTest, OneValueVolumeHasOneFullBin) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource volume = MakeVolume({20, 21, 22}, ScalarType::kFloat32, 7, 7, 1);
  ASSERT_TRUE(IngestTimeStep(fs.get(), "s", 0, &volume, IngestOptions{}, nullptr).ok());
  auto got = RecordedHistogram(fs.get(), "s");
  ASSERT_TRUE(got.ok()) << got.status().message();
  EXPECT_EQ(got->counts, std::vector<uint64_t>{20 * 21 * 22});
  EXPECT_EQ(got->min, 7);
  EXPECT_EQ(got->max, 7);
}

TEST(StepHistogramTest, StepWithoutHistogramSaysNotRecorded) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource volume = MakeVolume({20, 20, 20}, ScalarType::kUint8, 0, 255, 1);
  auto result = IngestTimeStep(fs.get(), "s", 0, &volume, IngestOptions{}, nullptr);
  ASSERT_TRUE(result.ok());
  ASSERT_TRUE(fs->RemoveFile(JoinPath(JoinPath("s", result->entry.directory), kHistogramFileName)).ok());
  auto got = RecordedHistogram(fs.get(), "s");
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.status().code(), Status::Code::kNotFound);
  EXPECT_NE(got.status().message().find("no histogram recorded"), std::string::npos) << got.status().message();
  auto store = Store::Open("s", fs.get());
  ASSERT_TRUE(store.ok());
  EXPECT_TRUE((*store)->Verify().ok());  // an earlier version's step still verifies
}

TEST(StepHistogramTest, DamagedHistogramIsCorruptionNamingTheFile) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource volume = MakeVolume({20, 20, 20}, ScalarType::kUint8, 0, 255, 1);
  auto result = IngestTimeStep(fs.get(), "s", 0, &volume, IngestOptions{}, nullptr);
  ASSERT_TRUE(result.ok());
  const std::string path = JoinPath(JoinPath("s", result->entry.directory), kHistogramFileName);
  // Counts that do not add up to the volume, in an intact blob.
  StepHistogram h = BruteHistogram(volume);
  h.counts[3] += 1;
  ASSERT_TRUE(WriteBlobFile(fs.get(), path, kHistogramBlobKind, EncodeStepHistogram(h)).ok());
  auto got = RecordedHistogram(fs.get(), "s");
  ASSERT_FALSE(got.ok());
  EXPECT_EQ(got.status().code(), Status::Code::kCorruption);
  EXPECT_NE(got.status().message().find(path), std::string::npos) << got.status().message();
  auto store = Store::Open("s", fs.get());
  ASSERT_TRUE(store.ok());
  EXPECT_FALSE((*store)->Verify().ok());
}

TEST(StepHistogramTest, CodecRoundTripsAndRejectsBadPayloads) {
  StepHistogram h;
  h.min = -3, h.max = 5, h.bin_lo = -3, h.bin_width = 0.5;
  h.counts = {1, 0, 7, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  const std::string bytes = EncodeStepHistogram(h);
  auto back = DecodeStepHistogram(bytes, 11, "f");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, h);
  EXPECT_FALSE(DecodeStepHistogram(bytes, 12, "f").ok());                          // wrong total
  EXPECT_FALSE(DecodeStepHistogram(bytes.substr(0, bytes.size() - 1), 11, "f").ok());  // truncated
  EXPECT_FALSE(DecodeStepHistogram(bytes.substr(0, 10), 11, "f").ok());
  StepHistogram reversed = h;
  reversed.min = 9;
  EXPECT_FALSE(DecodeStepHistogram(EncodeStepHistogram(reversed), 11, "f").ok());
  StepHistogram nan = h;
  nan.bin_width = std::nan("");
  EXPECT_FALSE(DecodeStepHistogram(EncodeStepHistogram(nan), 11, "f").ok());
}

}  // namespace
}  // namespace voxstore::index
