// A failed or cancelled ingest (a write failing at any point, as with ENOSPC, or a cancel) returns
// one line and removes what it wrote — its step directory, bucket and scratch files — leaving every
// published step byte-identical and readable (storage/store/catalog.h, StepWriter).
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "index/step/partitioned_ingest.h"
#include "index/step/time_step_ingest.h"
#include "index/step/time_step_reader.h"
#include "storage/testing_file_system.h"
#include "tests/support/memory_volume_source.h"

namespace voxstore::index {
namespace {

using testing::MemoryVolumeSource;
using Tree = std::map<std::string, std::string>;

MemoryVolumeSource Noise(Dims dims, uint32_t seed) {
  VolumeInfo info{dims, ScalarType::kUint16};
  std::vector<uint16_t> v(static_cast<size_t>(dims.Voxels()));
  std::mt19937 rng(seed);
  for (auto& x : v) x = static_cast<uint16_t>(rng() % 3000);
  return MemoryVolumeSource::FromSamples(info, v);
}

// Every file below `dir`, by path, with its bytes.
void Collect(FileSystem* fs, const std::string& dir, Tree* out) {
  const std::vector<std::string> names = fs->ListDir(dir).value();
  for (const std::string& name : names) {
    const std::string path = JoinPath(dir, name);
    if (fs->IsDirectory(path)) {
      Collect(fs, path, out);
    } else {
      (*out)[path] = ReadFileToString(fs, path).value();
    }
  }
}
Tree TreeOf(FileSystem* fs, const std::string& dir) {
  Tree t;
  Collect(fs, dir, &t);
  return t;
}

struct Case {
  std::string name;
  Dims dims;
  IngestOptions options;
  int partitions = 1;
};

std::vector<Case> Cases() {
  IngestOptions in_memory;
  in_memory.threads = 2;
  IngestOptions external;  // records beyond the budget: bucket files in the step directory
  external.threads = 2;
  const Dims big{41, 41, 33};
  external.memory_budget = IngestFixedMemoryBytes({big, ScalarType::kUint16}, 8) + kMinIngestRecordBytes;
  IngestOptions partitioned = external;
  partitioned.memory_budget =
      PartitionedIngestFixedMemoryBytes({big, ScalarType::kUint16}, 8) + kMinIngestRecordBytes;
  return {{"in memory", {21, 19, 18}, in_memory},
          {"external", big, external},
          {"partitioned external", big, partitioned, 2}};
}

Status Ingest(FileSystem* fs, const Case& c, int64_t t, VolumeSource* source, Progress* progress = nullptr) {
  if (c.partitions == 1) return IngestTimeStep(fs, "/s", t, source, c.options, progress).status();
  return IngestPartitionedTimeStep(fs, "/s", t, source, c.options, PartitionOptions{c.partitions, {}}, progress)
      .status();
}

// Every published step of the store opens and verifies.
void ExpectReadable(FileSystem* fs, const Case& c) {
  std::vector<std::string> stores = {"/s"};
  for (int r = 0; c.partitions > 1 && r < c.partitions; ++r) stores.push_back("/s/part-00" + std::to_string(r));
  for (const std::string& store : stores) {
    auto catalog = Catalog::Open(fs, store);
    ASSERT_TRUE(catalog.ok()) << catalog.status().message();
    if (store == "/s" && c.partitions > 1) continue;  // the top store holds no bricks
    for (int64_t t : catalog->timesteps()) {
      auto step = OpenTimeStep(fs, *catalog, t);
      ASSERT_TRUE(step.ok()) << step.status().message();
      EXPECT_TRUE(step->bricks->VerifyAll().ok());
    }
  }
}

TEST(IngestFailureTest, AWriteFailingAtEveryPointLeavesOnlyThePublishedSteps) {
  for (const Case& c : Cases()) {
    MemoryVolumeSource first = Noise(c.dims, 1), second = Noise(c.dims, 2);
    uint64_t n = 1;
    for (; n < 5000; ++n) {
      SCOPED_TRACE(c.name + ", failing write " + std::to_string(n));
      auto base = NewMemoryFileSystem();
      ASSERT_TRUE(Ingest(base.get(), c, 0, &first).ok());
      const Tree before = TreeOf(base.get(), "/s");
      FaultInjectingFileSystem fs(base.get());
      fs.FailNthWrite(n);
      const Status s = Ingest(&fs, c, 1, &second);
      if (s.ok()) break;
      EXPECT_EQ(s.message().find('\n'), std::string::npos) << s.message();
      EXPECT_NE(s.message().find("injected write failure"), std::string::npos) << s.message();
      // Nothing of the failed ingest is left: no step directory, bucket, scratch or temp file. (A
      // partitioned ingest failing between two partitions' publishes leaves the earlier partitions'
      // new entries, which the top catalog does not list; index/step/partitioned_ingest.h.)
      const Tree after = TreeOf(base.get(), "/s");
      if (c.partitions == 1) {
        EXPECT_EQ(after, before);
      } else {
        for (const auto& [path, bytes] : before) {
          if (path.find("catalog.json") == std::string::npos) {
            EXPECT_EQ(after.at(path), bytes) << path;
          }
        }
        EXPECT_EQ(after.at("/s/catalog.json"), before.at("/s/catalog.json"));
        for (const auto& [path, bytes] : after) {
          EXPECT_TRUE(before.count(path) || path.find("/t000001-") != std::string::npos) << path;
          EXPECT_EQ(path.find(".tmp"), std::string::npos) << path;
          EXPECT_EQ(path.find(kWriterLockFileName), std::string::npos) << path;
        }
        for (int r = 0; r < c.partitions; ++r) {  // a partition's step 1 files exist only when published
          auto part = Catalog::Open(base.get(), "/s/part-00" + std::to_string(r));
          ASSERT_TRUE(part.ok());
          const bool published = part->Find(1).has_value();
          const std::string prefix = "/s/part-00" + std::to_string(r) + "/t000001-";
          const bool files = std::any_of(after.begin(), after.end(), [&](const auto& f) { return f.first.starts_with(prefix); });
          EXPECT_EQ(files, published) << "partition " << r;
        }
      }
      ExpectReadable(base.get(), c);
      // The store still takes the step.
      ASSERT_TRUE(Ingest(base.get(), c, 1, &second).ok());
      ExpectReadable(base.get(), c);
    }
    EXPECT_GT(n, 10u) << c.name;  // the ingest has that many writes; each failed once
    EXPECT_LT(n, 5000u) << c.name;
  }
}

// Cancels after `after` progress reports.
class CancelAfter final : public Progress {
 public:
  explicit CancelAfter(int after) : left_(after) {}
  void Start(uint64_t) override {}
  void Advance(uint64_t) override { --left_; }
  bool Cancelled() const override { return left_ <= 0; }

 private:
  int left_;
};

TEST(IngestFailureTest, ACancelledIngestRemovesItsStepDirectory) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    MemoryVolumeSource first = Noise(c.dims, 1), second = Noise(c.dims, 2);
    auto fs = NewMemoryFileSystem();
    ASSERT_TRUE(Ingest(fs.get(), c, 0, &first).ok());
    const Tree before = TreeOf(fs.get(), "/s");
    for (int after : {1, 3, 10, 30}) {
      CancelAfter cancel(after);
      const Status s = Ingest(fs.get(), c, 1, &second, &cancel);
      if (s.ok()) break;
      EXPECT_EQ(s.code(), Status::Code::kCancelled) << s.message();
      EXPECT_EQ(TreeOf(fs.get(), "/s"), before) << "cancelled after " << after;
    }
    ExpectReadable(fs.get(), c);
  }
}

}  // namespace
}  // namespace voxstore::index
