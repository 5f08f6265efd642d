// Partitioned ingest and its reader: each partition is a complete plain store holding its striped
// share of the metacells, the external path writes the same stores, and an interrupted re-ingest
// is detected by the ingest tokens instead of mixing two ingests.
#include "index/step/partitioned_ingest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "index/partition/span_space_striping.h"
#include "index/step/partitioned_reader.h"
#include "storage/metacell/metacell_record.h"
#include "storage/testing_file_system.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::index {
namespace {

using testing::MemoryVolumeSource;

MemoryVolumeSource MakeVolume(Dims dims, uint32_t seed) {
  std::vector<uint16_t> v(static_cast<size_t>(dims.Voxels()));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(0, 40);
  size_t i = 0;
  for (int64_t z = 0; z < dims.z; ++z)
    for (int64_t y = 0; y < dims.y; ++y)
      for (int64_t x = 0; x < dims.x; ++x) {
        const double f = 1000 + 800 * std::sin(x * 0.25) * std::cos(y * 0.2 + z * 0.15);
        v[i++] = static_cast<uint16_t>(z < 9 ? 0 : f + noise(rng));
      }
  return MemoryVolumeSource::FromSamples(VolumeInfo{dims, ScalarType::kUint16}, v);
}

// id → record bytes of every record in a store step's brick file.
std::map<uint32_t, std::string> StepRecords(const TimeStep& step) {
  std::map<uint32_t, std::string> out;
  const size_t rb = step.bricks->record_bytes();
  EXPECT_TRUE(step.bricks->ReadRecords(0, step.bricks->record_count(), [&](const char* r, size_t n) {
    for (size_t i = 0; i < n; ++i) out[RecordId(r + i * rb)] = std::string(r + i * rb, rb);
    return Status::Ok();
  }).ok());
  return out;
}

IngestOptions NoBlocks() {
  IngestOptions o;
  o.metacell_size = 4;
  return o;
}

TEST(PartitionedIngestTest, PartitionsArePlainStoresHoldingTheStripedShares) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = MakeVolume({33, 29, 41}, 1);
  ASSERT_TRUE(IngestTimeStep(fs.get(), "/plain", 0, &source, NoBlocks(), nullptr).ok());
  auto result = IngestPartitionedTimeStep(fs.get(), "/s", 0, &source, NoBlocks(), {.partitions = 3}, nullptr);
  ASSERT_TRUE(result.ok()) << result.status().message();

  auto plain_catalog = Catalog::Open(fs.get(), "/plain");
  ASSERT_TRUE(plain_catalog.ok());
  auto plain = OpenTimeStep(fs.get(), *plain_catalog, 0);
  ASSERT_TRUE(plain.ok());
  const auto all = StepRecords(*plain);
  EXPECT_EQ(result->entry.stats.metacells, all.size());
  EXPECT_EQ(result->entry.stats.distinct_intervals, plain->entry.stats.distinct_intervals);

  // The expected shares: the striping of the plain store's intervals.
  std::vector<MetacellInterval> intervals;
  for (const auto& [id, r] : all) intervals.push_back(RecordInterval(r.data(), ScalarType::kUint16));
  const auto shares = StripeIntervals(intervals, 3);

  auto store = OpenPartitionedStore(fs.get(), "/s");
  ASSERT_TRUE(store.ok()) << store.status().message();
  ASSERT_EQ(store->partitions(), 3);
  EXPECT_EQ(store->layout.PartitionPath(2), "/s/part-002");
  std::map<uint32_t, std::string> united;
  for (int r = 0; r < 3; ++r) {
    auto step = OpenPartitionTimeStep(fs.get(), *store, r, 0);
    ASSERT_TRUE(step.ok()) << step.status().message();
    EXPECT_EQ(IngestToken(step->entry), result->token);
    // The chunk summary that lets a query read each brick prefix in one request.
    EXPECT_EQ(step->tree.records_per_chunk(), plain->tree.records_per_chunk());
    EXPECT_GT(step->tree.records_per_chunk(), 0u);
    const auto records = StepRecords(*step);
    ASSERT_EQ(records.size(), shares[r].size());
    for (const MetacellInterval& iv : shares[r]) EXPECT_TRUE(records.count(iv.id)) << "rank " << r;
    united.insert(records.begin(), records.end());
    // Each partition is a plain store of its own.
    auto own = Catalog::Open(fs.get(), store->layout.PartitionPath(r));
    ASSERT_TRUE(own.ok());
    EXPECT_EQ(own->description().partitions, 1);
  }
  EXPECT_EQ(united, all);
  EXPECT_EQ(IngestToken(*store->catalog.Find(0)), result->token);
}

TEST(PartitionedIngestTest, ExternalPathWritesTheSamePartitions) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = MakeVolume({41, 37, 45}, 2);
  auto in_memory = IngestPartitionedTimeStep(fs.get(), "/a", 0, &source, NoBlocks(), {.partitions = 4}, nullptr);
  ASSERT_TRUE(in_memory.ok()) << in_memory.status().message();
  EXPECT_FALSE(in_memory->external);
  IngestOptions tight = NoBlocks();
  tight.memory_budget = PartitionedIngestFixedMemoryBytes(source.info(), 4) + kMinIngestRecordBytes;
  auto external = IngestPartitionedTimeStep(fs.get(), "/b", 0, &source, tight, {.partitions = 4}, nullptr);
  ASSERT_TRUE(external.ok()) << external.status().message();
  EXPECT_TRUE(external->external);
  EXPECT_GT(external->buckets, 1u);
  for (int r = 0; r < 4; ++r) {
    const std::string name = DefaultPartitionDirName(r);
    auto a = Catalog::Open(fs.get(), "/a/" + name);
    auto b = Catalog::Open(fs.get(), "/b/" + name);
    ASSERT_TRUE(a.ok() && b.ok());
    auto bricks_a = ReadFileToString(fs.get(), JoinPath(a->StepPath(*a->Find(0)), kBricksFileName));
    auto bricks_b = ReadFileToString(fs.get(), JoinPath(b->StepPath(*b->Find(0)), kBricksFileName));
    ASSERT_TRUE(bricks_a.ok() && bricks_b.ok());
    EXPECT_EQ(*bricks_a, *bricks_b) << "partition " << r;
  }
  // The buckets lived in the top step directory and are gone.
  auto top = Catalog::Open(fs.get(), "/b");
  ASSERT_TRUE(top.ok());
  auto names = fs->ListDir(top->StepPath(*top->Find(0)));
  ASSERT_TRUE(names.ok());
  EXPECT_TRUE(names->empty());
}

TEST(PartitionedIngestTest, PartitionDirsAreRecordedAndMustMatchLater) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = MakeVolume({20, 20, 20}, 3);
  const PartitionOptions dirs{.partitions = 2, .dirs = {"/disk0/p", "local1"}};
  ASSERT_TRUE(IngestPartitionedTimeStep(fs.get(), "/s", 0, &source, NoBlocks(), dirs, nullptr).ok());
  EXPECT_TRUE(fs->FileExists("/disk0/p/catalog.json"));
  EXPECT_TRUE(fs->FileExists("/s/local1/catalog.json"));
  // A later step without --partition-dirs uses the recorded ones.
  ASSERT_TRUE(IngestPartitionedTimeStep(fs.get(), "/s", 1, &source, NoBlocks(), {.partitions = 2}, nullptr).ok());
  auto store = OpenPartitionedStore(fs.get(), "/s");
  ASSERT_TRUE(store.ok());
  EXPECT_TRUE(OpenPartitionTimeStep(fs.get(), *store, 0, 1).ok());
  auto other = IngestPartitionedTimeStep(fs.get(), "/s", 2, &source, NoBlocks(),
                                         {.partitions = 2, .dirs = {"/disk0/p", "elsewhere"}}, nullptr);
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.status().message(),
            "store /s: its partitions.json records other partition directories than requested");
  auto count = IngestPartitionedTimeStep(fs.get(), "/s", 2, &source, NoBlocks(), {.partitions = 3}, nullptr);
  ASSERT_FALSE(count.ok());
  EXPECT_NE(count.status().message().find("partition count 2 differs"), std::string::npos) << count.status().message();
  auto one = IngestPartitionedTimeStep(fs.get(), "/t", 0, &source, NoBlocks(), {.partitions = 1}, nullptr);
  EXPECT_FALSE(one.ok());
}

TEST(PartitionedIngestTest, MissingOrForeignPartitionIsOneLineError) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = MakeVolume({20, 20, 20}, 4);
  ASSERT_TRUE(IngestPartitionedTimeStep(fs.get(), "/s", 0, &source, NoBlocks(), {.partitions = 2}, nullptr).ok());
  ASSERT_TRUE(fs->RemoveFile("/s/part-001/catalog.json").ok());
  auto store = OpenPartitionedStore(fs.get(), "/s");
  ASSERT_TRUE(store.ok());
  auto step = OpenPartitionTimeStep(fs.get(), *store, 1, 0);
  ASSERT_FALSE(step.ok());
  EXPECT_EQ(step.status().message(),
            "store /s: partition 1 (/s/part-001): /s/part-001: not a voxstore store (no catalog.json)");
  EXPECT_TRUE(OpenPartitionTimeStep(fs.get(), *store, 0, 0).ok());
}

TEST(PartitionedIngestTest, OpeningTheTopCatalogAsAPlainStepNamesThePartitions) {
  auto fs = NewMemoryFileSystem();
  MemoryVolumeSource source = MakeVolume({20, 20, 20}, 5);
  ASSERT_TRUE(IngestPartitionedTimeStep(fs.get(), "/s", 0, &source, NoBlocks(), {.partitions = 2}, nullptr).ok());
  auto catalog = Catalog::Open(fs.get(), "/s");
  ASSERT_TRUE(catalog.ok());
  auto step = OpenTimeStep(fs.get(), *catalog, 0);
  ASSERT_FALSE(step.ok());
  EXPECT_EQ(step.status().message(),
            "store /s is split into 2 partitions: query it with voxstore query (one rank per partition), or open "
            "one partition's directory");
}

// Kills a re-ingest of step 0 at every append: each partition then holds the old or the new step,
// and the reader either sees one ingest everywhere or names a partition of the other one.
TEST(PartitionedIngestTest, InterruptedReingestNeverMixesTwoIngests) {
  auto base = NewMemoryFileSystem();
  MemoryVolumeSource first = MakeVolume({17, 17, 17}, 5);
  ASSERT_TRUE(IngestPartitionedTimeStep(base.get(), "/s", 0, &first, NoBlocks(), {.partitions = 3}, nullptr).ok());
  FaultInjectingFileSystem probe(base.get());
  MemoryVolumeSource counting = MakeVolume({17, 17, 17}, 6);
  ASSERT_TRUE(IngestPartitionedTimeStep(&probe, "/probe", 0, &counting, NoBlocks(), {.partitions = 3}, nullptr).ok());
  const uint64_t appends = probe.appends();
  int mixed = 0, consistent = 0;
  for (uint64_t n = 1; n <= appends; n += std::max<uint64_t>(1, appends / 40)) {
    auto fs = NewMemoryFileSystem();
    MemoryVolumeSource a = MakeVolume({17, 17, 17}, 5);
    ASSERT_TRUE(IngestPartitionedTimeStep(fs.get(), "/s", 0, &a, NoBlocks(), {.partitions = 3}, nullptr).ok());
    FaultInjectingFileSystem faulty(fs.get());
    faulty.FailNthWrite(n);
    MemoryVolumeSource b = MakeVolume({17, 17, 17}, 6);
    auto result = IngestPartitionedTimeStep(&faulty, "/s", 0, &b, NoBlocks(), {.partitions = 3}, nullptr);
    if (result.ok()) continue;
    auto store = OpenPartitionedStore(fs.get(), "/s");
    ASSERT_TRUE(store.ok()) << store.status().message();
    bool all_ok = true;
    for (int r = 0; r < 3; ++r) {
      auto step = OpenPartitionTimeStep(fs.get(), *store, r, 0);
      if (!step.ok()) {
        all_ok = false;
        EXPECT_NE(step.status().message().find("an interrupted ingest? ingest the step again"), std::string::npos)
            << step.status().message();
      }
    }
    (all_ok ? consistent : mixed)++;
  }
  EXPECT_GT(consistent, 0);
  EXPECT_GT(mixed, 0);
}

}  // namespace
}  // namespace voxstore::index
