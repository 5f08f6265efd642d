#include "storage/metacell/metacell_encoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "storage/base/endian.h"
#include "storage/metacell/metacell_record.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore {
namespace {

using testing::MemoryVolumeSource;

// Random samples of T; the box x < nx/2, z < nz/2 is constant so that some metacells are constant.
template <typename T>
std::vector<T> MakeVolume(Dims d, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<T> v(static_cast<size_t>(d.Voxels()));
  for (int64_t z = 0; z < d.z; ++z) {
    for (int64_t y = 0; y < d.y; ++y) {
      for (int64_t x = 0; x < d.x; ++x) {
        T s;
        if (x < d.x / 2 && z < d.z / 2) {
          s = static_cast<T>(7);
        } else if constexpr (std::is_floating_point_v<T>) {
          s = std::uniform_real_distribution<T>(-1000, 1000)(rng);
        } else {
          s = static_cast<T>(std::uniform_int_distribution<int>(std::numeric_limits<T>::lowest(),
                                                                std::numeric_limits<T>::max())(rng));
        }
        v[static_cast<size_t>(x + d.x * (y + d.y * z))] = s;
      }
    }
  }
  return v;
}

// The oracle: the record of metacell `id`, computed directly from the whole volume.
template <typename T>
std::vector<char> ExpectedRecord(const std::vector<T>& vol, Dims d, int m, uint32_t id) {
  const MetacellGrid grid(d, m);
  const Dims g = grid.counts();
  const int64_t a = id % g.x, b = (id / g.x) % g.y, c = id / (g.x * g.y);
  std::vector<T> values;
  for (int k = 0; k <= m; ++k) {
    for (int j = 0; j <= m; ++j) {
      for (int i = 0; i <= m; ++i) {
        const int64_t x = std::min<int64_t>(a * m + i, d.x - 1);
        const int64_t y = std::min<int64_t>(b * m + j, d.y - 1);
        const int64_t z = std::min<int64_t>(c * m + k, d.z - 1);
        values.push_back(vol[static_cast<size_t>(x + d.x * (y + d.y * z))]);
      }
    }
  }
  std::vector<char> rec(4 + (2 + values.size()) * sizeof(T));
  StoreLE<uint32_t>(rec.data(), id);
  StoreLE<T>(rec.data() + 4, *std::min_element(values.begin(), values.end()));
  StoreLE<T>(rec.data() + 4 + sizeof(T), *std::max_element(values.begin(), values.end()));
  for (size_t i = 0; i < values.size(); ++i) StoreLE<T>(rec.data() + 4 + (2 + i) * sizeof(T), values[i]);
  return rec;
}

template <typename T>
void CheckEncoding(Dims d, int m, int threads) {
  SCOPED_TRACE(DimsToString(d) + " m=" + std::to_string(m) + " type=" +
               std::string(ScalarTypeName(ScalarTypeOf<T>::value)) + " threads=" + std::to_string(threads));
  const std::vector<T> vol = MakeVolume<T>(d, static_cast<uint32_t>(d.x * 131 + d.y * 17 + d.z + m));
  const VolumeInfo info{d, ScalarTypeOf<T>::value};
  MemoryVolumeSource source = MemoryVolumeSource::FromSamples(info, vol);
  const MetacellGrid grid(d, m);
  const size_t record_bytes = grid.RecordBytes(info.type);
  const Dims g = grid.counts();

  int64_t next_layer = 0;
  int64_t constant = 0;
  ASSERT_TRUE(ForEachMetacellLayer(&source, grid, nullptr,
                                   [&](int64_t layer, const char* records, size_t count) {
                                     EXPECT_EQ(layer, next_layer++);
                                     EXPECT_EQ(count, static_cast<size_t>(g.x * g.y));
                                     for (size_t r = 0; r < count; ++r) {
                                       const char* rec = records + r * record_bytes;
                                       const auto id = static_cast<uint32_t>(layer * g.x * g.y + r);
                                       const std::vector<char> want = ExpectedRecord(vol, d, m, id);
                                       EXPECT_EQ(std::vector<char>(rec, rec + record_bytes), want) << "id " << id;
                                       EXPECT_EQ(RecordId(rec), id);
                                       const bool want_constant = RecordVmin<T>(want.data()) == RecordVmax<T>(want.data());
                                       EXPECT_EQ(IsConstantRecord(rec, info.type), want_constant);
                                       constant += want_constant;
                                     }
                                     return Status::Ok();
                                   },
                                   {threads})
                  .ok());
  EXPECT_EQ(next_layer, g.z);
  EXPECT_EQ(source.slices_read(), d.z);  // every slice read once
  EXPECT_EQ(source.slices_reread(), 0);
  if (d.x / 2 > m && d.z / 2 > m) {
    EXPECT_GT(constant, 0);  // the constant box holds a whole metacell
  }
}

template <typename T>
class MetacellEncoderTest : public ::testing::Test {};
using SampleTypes = ::testing::Types<uint8_t, uint16_t, int16_t, float>;
TYPED_TEST_SUITE(MetacellEncoderTest, SampleTypes);

TYPED_TEST(MetacellEncoderTest, RecordsMatchDirectComputationForOddSizes) {
  for (int m : {4, 8, 16}) {
    for (Dims d : {Dims{13, 9, 17}, Dims{2, 2, 2}, Dims{17, 17, 2}, Dims{33, 5, 40}}) {
      CheckEncoding<TypeParam>(d, m, 0);
    }
  }
}

TYPED_TEST(MetacellEncoderTest, SameRecordsWithOneOrManyThreads) {
  CheckEncoding<TypeParam>(Dims{37, 29, 21}, 4, 1);
  CheckEncoding<TypeParam>(Dims{37, 29, 21}, 4, 3);
}

TEST(MetacellEncoderTest, PartialMetacellRepeatsNearestInsideVertex) {
  // 6 x 3 x 2 with m = 4: metacell 1 in x covers vertices x = 4..5 only.
  const Dims d{6, 3, 2};
  std::vector<uint8_t> vol(static_cast<size_t>(d.Voxels()));
  for (size_t i = 0; i < vol.size(); ++i) vol[i] = static_cast<uint8_t>(i);
  MemoryVolumeSource source = MemoryVolumeSource::FromSamples(VolumeInfo{d, ScalarType::kUint8}, vol);
  const MetacellGrid grid(d, 4);
  std::vector<char> layer0;
  ASSERT_TRUE(ForEachMetacellLayer(&source, grid, nullptr, [&](int64_t, const char* records, size_t count) {
                layer0.assign(records, records + count * grid.RecordBytes(ScalarType::kUint8));
                return Status::Ok();
              }).ok());
  const char* rec = layer0.data() + grid.RecordBytes(ScalarType::kUint8);  // metacell (1, 0, 0)
  ASSERT_EQ(RecordId(rec), 1u);
  // Vertex (i, j, k) of the record holds sample (min(4 + i, 5), min(j, 2), min(k, 1)).
  EXPECT_EQ(RecordValue<uint8_t>(rec, 0), vol[4]);
  EXPECT_EQ(RecordValue<uint8_t>(rec, 1), vol[5]);
  EXPECT_EQ(RecordValue<uint8_t>(rec, 4), vol[5]);
  const size_t last = grid.ValueCount() - 1;
  EXPECT_EQ(RecordValue<uint8_t>(rec, last), vol[5 + 6 * (2 + 3 * 1)]);
  EXPECT_EQ(RecordVmin<uint8_t>(rec), vol[4]);
  EXPECT_EQ(RecordVmax<uint8_t>(rec), vol[5 + 6 * (2 + 3 * 1)]);
  const MetacellInterval interval = RecordInterval(rec, ScalarType::kUint8);
  EXPECT_EQ(interval.id, 1u);
  EXPECT_EQ(interval.vmin, vol[4]);
  std::vector<uint8_t> values(grid.ValueCount());
  RecordValues<uint8_t>(rec, values.size(), values.data());
  EXPECT_EQ(values[last], vol[5 + 6 * (2 + 3 * 1)]);
}

TEST(MetacellEncoderTest, ConstantVolumeGivesOnlyConstantRecords) {
  const Dims d{10, 10, 10};
  std::vector<int16_t> vol(static_cast<size_t>(d.Voxels()), -5);
  MemoryVolumeSource source = MemoryVolumeSource::FromSamples(VolumeInfo{d, ScalarType::kInt16}, vol);
  const MetacellGrid grid(d, 4);
  int64_t records_seen = 0;
  ASSERT_TRUE(ForEachMetacellLayer(&source, grid, nullptr, [&](int64_t, const char* records, size_t count) {
                for (size_t r = 0; r < count; ++r) {
                  const char* rec = records + r * grid.RecordBytes(ScalarType::kInt16);
                  EXPECT_TRUE(IsConstantRecord(rec, ScalarType::kInt16));
                  EXPECT_EQ(RecordVmin<int16_t>(rec), -5);
                }
                records_seen += static_cast<int64_t>(count);
                return Status::Ok();
              }).ok());
  EXPECT_EQ(records_seen, grid.total());
}

TEST(MetacellEncoderTest, RejectsGridOfOtherDims) {
  std::vector<uint8_t> vol(8 * 8 * 8);
  MemoryVolumeSource source = MemoryVolumeSource::FromSamples(VolumeInfo{{8, 8, 8}, ScalarType::kUint8}, vol);
  const Status s = ForEachMetacellLayer(&source, MetacellGrid({8, 8, 9}, 4), nullptr,
                                        [](int64_t, const char*, size_t) { return Status::Ok(); });
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("8x8x9"), std::string::npos) << s.message();
}

TEST(MetacellEncoderTest, RejectsNaNSampleNamingItsPosition) {
  const Dims d{9, 9, 9};
  std::vector<float> vol(static_cast<size_t>(d.Voxels()), 1.0f);
  vol[3 + 9 * (4 + 9 * 6)] = std::numeric_limits<float>::quiet_NaN();
  MemoryVolumeSource source = MemoryVolumeSource::FromSamples(VolumeInfo{d, ScalarType::kFloat32}, vol);
  const Status s = ForEachMetacellLayer(&source, MetacellGrid(d, 4), nullptr,
                                        [](int64_t, const char*, size_t) { return Status::Ok(); });
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("(3, 4, 6)"), std::string::npos) << s.message();
}

TEST(MetacellEncoderTest, CallbackErrorStopsEncoding) {
  std::vector<uint8_t> vol(20 * 20 * 20);
  MemoryVolumeSource source = MemoryVolumeSource::FromSamples(VolumeInfo{{20, 20, 20}, ScalarType::kUint8}, vol);
  int calls = 0;
  const Status s = ForEachMetacellLayer(&source, MetacellGrid({20, 20, 20}, 4), nullptr,
                                        [&](int64_t layer, const char*, size_t) {
                                          ++calls;
                                          return layer == 1 ? Status::IOError("disk full") : Status::Ok();
                                        });
  EXPECT_EQ(s.code(), Status::Code::kIOError);
  EXPECT_EQ(calls, 2);
}

class CancelAfter final : public Progress {
 public:
  explicit CancelAfter(uint64_t bytes) : limit_(bytes) {}
  void Start(uint64_t total) override { total_ = total; }
  void Advance(uint64_t done) override { done_ += done; }
  bool Cancelled() const override { return done_ >= limit_; }
  uint64_t total_ = 0;
  std::atomic<uint64_t> done_{0};

 private:
  uint64_t limit_;
};

TEST(MetacellEncoderTest, ReportsProgressAndStopsWhenCancelled) {
  const Dims d{16, 16, 33};
  std::vector<uint8_t> vol(static_cast<size_t>(d.Voxels()));
  MemoryVolumeSource source = MemoryVolumeSource::FromSamples(VolumeInfo{d, ScalarType::kUint8}, vol);
  auto ignore = [](int64_t, const char*, size_t) { return Status::Ok(); };

  CancelAfter never(~uint64_t{0});
  ASSERT_TRUE(ForEachMetacellLayer(&source, MetacellGrid(d, 8), &never, ignore).ok());
  EXPECT_EQ(never.total_, static_cast<uint64_t>(d.Voxels()));
  EXPECT_EQ(never.done_, static_cast<uint64_t>(d.Voxels()));

  CancelAfter soon(1);
  const Status s = ForEachMetacellLayer(&source, MetacellGrid(d, 8), &soon, ignore);
  EXPECT_EQ(s.code(), Status::Code::kCancelled);
}

}  // namespace
}  // namespace voxstore
