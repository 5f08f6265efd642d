#include "index/step/time_step_ingest.h"

#include <gtest/gtest.h>

#include <random>

#include "index/spatial/metacell_map.h"
#include "index/step/gradient_ranges.h"
#include "index/step/time_step_reader.h"
#include "storage/metacell/metacell_record.h"
#include "storage/testing_file_system.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::index {
namespace {

using testing::MemoryVolumeSource;

// A volume of `type` with smooth structure (so bricks hold several metacells) plus noise.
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
          *v++ = static_cast<T>(z < 17 ? 0 : f * hi);  // a constant slab: metacells left out
        }
  });
  return MemoryVolumeSource(info, std::move(bytes));
}

Result<std::string> StepBricks(FileSystem* fs, const std::string& store, int64_t t) {
  VOXSTORE_ASSIGN_OR_RETURN(Catalog catalog, Catalog::Open(fs, store));
  auto entry = catalog.Find(t);
  if (!entry) return Status::NotFound("no step");
  return ReadFileToString(fs, JoinPath(catalog.StepPath(*entry), kBricksFileName));
}

TEST(TimeStepIngestTest, ExternalPathWritesTheSameStoreAsTheInMemoryPath) {
  for (ScalarType type : {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16, ScalarType::kFloat32}) {
    for (Compression compression : {Compression::kNone, Compression::kZstd}) {
      auto fs = NewMemoryFileSystem();
      MemoryVolumeSource source = MakeVolume({41, 37, 53}, type, 3);
      IngestOptions options;
      options.compression = compression;
      auto in_memory = IngestTimeStep(fs.get(), "/a", 0, &source, options, nullptr);
      ASSERT_TRUE(in_memory.ok()) << in_memory.status().message();
      EXPECT_FALSE(in_memory->external);
      // Just above the fixed needs: the records go through several bucket files.
      options.memory_budget = IngestFixedMemoryBytes(source.info(), 8) + kMinIngestRecordBytes;
      auto external = IngestTimeStep(fs.get(), "/b", 0, &source, options, nullptr);
      ASSERT_TRUE(external.ok()) << external.status().message();
      EXPECT_TRUE(external->external);
      EXPECT_GT(external->buckets, 1u);
      auto a = StepBricks(fs.get(), "/a", 0);
      auto b = StepBricks(fs.get(), "/b", 0);
      ASSERT_TRUE(a.ok() && b.ok());
      EXPECT_EQ(*a, *b) << ScalarTypeName(type);
      EXPECT_EQ(in_memory->entry.stats, external->entry.stats);
      // No bucket file is left behind.
      auto catalog = Catalog::Open(fs.get(), "/b");
      ASSERT_TRUE(catalog.ok());
      auto names = fs->ListDir(catalog->StepPath(*catalog->Find(0)));
      ASSERT_TRUE(names.ok());
      EXPECT_EQ(*names, (std::vector<std::string>{kBricksFileName, kGradientRangesFileName, kHistogramFileName,
                                                  kIndexFileName, kMetacellMapFileName}));
    }
  }
}

TEST(TimeStepIngestTest, BricksHoldExactlyTheNonConstantMetacellsInTreeOrder) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = MakeVolume({30, 26, 34}, ScalarType::kUint16, 5);
  auto result = IngestTimeStep(fs.get(), "/s", 2, &source, {}, nullptr);
  ASSERT_TRUE(result.ok()) << result.status().message();
  auto catalog = Catalog::Open(fs.get(), "/s");
  ASSERT_TRUE(catalog.ok());
  auto step = OpenTimeStep(fs.get(), *catalog, 2);
  ASSERT_TRUE(step.ok()) << step.status().message();
  // Records in file order follow the tree's bricks: per index entry, vmax equal, vmin increasing.
  for (const auto& e : step->tree.entries()) {
    double last_vmin = -1e300;
    ASSERT_TRUE(step->bricks
                    ->ReadRecords(e.position, e.count,
                                  [&](const char* r, size_t n) {
                                    for (size_t i = 0; i < n; ++i, r += step->bricks->record_bytes()) {
                                      const MetacellInterval iv = RecordInterval(r, ScalarType::kUint16);
                                      EXPECT_EQ(iv.vmax, e.vmax);
                                      EXPECT_GE(iv.vmin, last_vmin);
                                      EXPECT_LT(iv.vmin, iv.vmax);
                                      last_vmin = iv.vmin;
                                    }
                                    return Status::Ok();
                                  })
                    .ok());
  }
  const MetacellGrid grid({30, 26, 34}, 8);
  EXPECT_LT(step->tree.record_count(), static_cast<uint64_t>(grid.total()));  // the constant slab is left out
  EXPECT_EQ(result->entry.stats.metacells, step->tree.record_count());
}

// The index's chunk summary is only valid for the chunk size it was built for: an index of the
// same records written for zstd chunks, next to uncompressed bricks, is refused in one line.
TEST(TimeStepIngestTest, OpenRefusesAnIndexSummarizingOtherChunks) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = MakeVolume({30, 26, 34}, ScalarType::kUint8, 7);
  IngestOptions options;
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/plain", 0, &source, options, nullptr).ok());
  options.compression = Compression::kZstd;
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/zstd", 0, &source, options, nullptr).ok());
  auto plain = Catalog::Open(fs.get(), "/plain");
  auto zstd = Catalog::Open(fs.get(), "/zstd");
  ASSERT_TRUE(plain.ok() && zstd.ok());
  auto plain_step = OpenTimeStep(fs.get(), *plain, 0);
  auto zstd_step = OpenTimeStep(fs.get(), *zstd, 0);
  ASSERT_TRUE(plain_step.ok() && zstd_step.ok());
  ASSERT_EQ(plain_step->tree.record_count(), zstd_step->tree.record_count());
  ASSERT_NE(plain_step->bricks->records_per_chunk(), zstd_step->bricks->records_per_chunk());
  const std::string plain_index = JoinPath(plain->StepPath(*plain->Find(0)), kIndexFileName);
  auto zstd_index = ReadFileToString(fs.get(), JoinPath(zstd->StepPath(*zstd->Find(0)), kIndexFileName));
  ASSERT_TRUE(zstd_index.ok());
  ASSERT_TRUE(WriteFileAtomically(fs.get(), plain_index, *zstd_index).ok());
  auto step = OpenTimeStep(fs.get(), *plain, 0);
  ASSERT_FALSE(step.ok());
  const std::string& message = step.status().message();
  EXPECT_NE(message.find(kBricksFileName), std::string::npos) << message;
  EXPECT_NE(message.find("summarizes chunks of " + std::to_string(zstd_step->bricks->records_per_chunk())),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(TimeStepIngestTest, RejectsAStepWhoseGridDiffersFromTheStore) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource a = MakeVolume({20, 20, 20}, ScalarType::kUint8, 1);
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/s", 0, &a, {}, nullptr).ok());
  MemoryVolumeSource b = MakeVolume({20, 20, 21}, ScalarType::kUint8, 1);
  auto r = IngestTimeStep(fs.get(), "/s", 1, &b, {}, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("20x20x20"), std::string::npos) << r.status().message();
  MemoryVolumeSource c = MakeVolume({20, 20, 20}, ScalarType::kUint16, 1);
  EXPECT_FALSE(IngestTimeStep(fs.get(), "/s", 1, &c, {}, nullptr).ok());
}

TEST(TimeStepIngestTest, RejectsABudgetBelowWhatTheVolumeNeeds) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource a = MakeVolume({20, 20, 20}, ScalarType::kUint8, 1);
  IngestOptions options;
  options.memory_budget = 1u << 20;
  auto r = IngestTimeStep(fs.get(), "/s", 0, &a, options, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("needs at least"), std::string::npos) << r.status().message();
}

// A source that holds memory of its own for reading (as HDF5's chunk cache does).
class HoldingSource final : public VolumeSource {
 public:
  HoldingSource(VolumeSource* base, uint64_t held) : base_(base), held_(held) {}
  const VolumeInfo& info() const override { return base_->info(); }
  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    return base_->ReadSlices(z_begin, z_count, out);
  }
  std::string Describe() const override { return base_->Describe(); }
  uint64_t MemoryBytes() const override { return held_; }

 private:
  VolumeSource* base_;
  uint64_t held_;
};

TEST(TimeStepIngestTest, CountsTheSourcesOwnMemoryInTheBudget) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource a = MakeVolume({20, 20, 20}, ScalarType::kUint8, 1);
  const uint64_t held = 64u << 20;
  HoldingSource holding(&a, held);
  IngestOptions options;
  options.memory_budget = IngestFixedMemoryBytes(a.info(), 8) + kMinIngestRecordBytes;
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/s", 0, &a, options, nullptr).ok());
  auto refused = IngestTimeStep(fs.get(), "/s", 1, &holding, options, nullptr);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("needs at least"), std::string::npos) << refused.status().message();
  options.memory_budget += held;
  EXPECT_TRUE(IngestTimeStep(fs.get(), "/s", 1, &holding, options, nullptr).ok());
}

// Fails the Nth write of a replacing ingest for every N: the published step stays byte-identical
// and readable, and the catalog never lists a step whose files are incomplete.
TEST(TimeStepIngestCrashTest, KeepsPublishedStepsWhenAWriteFails) {
  auto base = NewMemoryFileSystem();
  FaultInjectingFileSystem fs(base.get());
  MemoryVolumeSource first = MakeVolume({33, 25, 29}, ScalarType::kUint8, 1);
  ASSERT_TRUE(IngestTimeStep(&fs, "/s", 0, &first, {}, nullptr).ok());
  auto published = StepBricks(&fs, "/s", 0);
  ASSERT_TRUE(published.ok());
  MemoryVolumeSource second = MakeVolume({33, 25, 29}, ScalarType::kUint8, 2);
  IngestOptions external;  // exercises the bucket files too
  external.memory_budget = IngestFixedMemoryBytes(second.info(), 8) + kMinIngestRecordBytes;
  for (const IngestOptions& options : {IngestOptions{}, external}) {
    const uint64_t before = fs.appends();
    ASSERT_TRUE(IngestTimeStep(&fs, "/t", 0, &second, options, nullptr).ok());
    const uint64_t writes = fs.appends() - before;
    ASSERT_GT(writes, 3u);
    for (uint64_t n = 1; n <= writes; ++n) {
      fs.FailNthWrite(n);
      for (int64_t t : {0, 1}) {  // replace step 0, or add step 1
        auto r = IngestTimeStep(&fs, "/s", t, &second, options, nullptr);
        fs.FailNthWrite(0);
        auto now = StepBricks(&fs, "/s", 0);
        ASSERT_TRUE(now.ok()) << "write " << n << ": " << now.status().message();
        if (!r.ok() || t == 1) {
          EXPECT_EQ(*now, *published) << "write " << n;
        }
        auto catalog = Catalog::Open(&fs, "/s");
        ASSERT_TRUE(catalog.ok());
        for (int64_t s : catalog->timesteps()) {
          auto step = OpenTimeStep(&fs, *catalog, s);
          ASSERT_TRUE(step.ok()) << "write " << n << ": " << step.status().message();
          EXPECT_TRUE(step->bricks->VerifyAll().ok());
        }
        if (r.ok()) {  // put the original step 0 back for the next round
          ASSERT_TRUE(IngestTimeStep(&fs, "/s", 0, &first, {}, nullptr).ok());
        }
      }
    }
  }
}

}  // namespace
}  // namespace voxstore::index
