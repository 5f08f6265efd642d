// partitions.json round trip, path resolution, malformed contents, ingest tokens.
#include "index/partition/partition_layout.h"

#include <gtest/gtest.h>

namespace voxstore::index {
namespace {

TEST(PartitionLayoutTest, RoundTripsAndResolvesRelativeAndAbsoluteDirectories) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  const PartitionLayout layout{"/s", {DefaultPartitionDirName(0), "/disk1/p1", "../elsewhere"}};
  ASSERT_TRUE(WritePartitionLayout(fs.get(), layout).ok());
  auto read = ReadPartitionLayout(fs.get(), "/s");
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->dirs, layout.dirs);
  EXPECT_EQ(read->partitions(), 3);
  EXPECT_EQ(read->PartitionPath(0), "/s/part-000");
  EXPECT_EQ(read->PartitionPath(1), "/disk1/p1");
  EXPECT_EQ(read->PartitionPath(2), "/s/../elsewhere");
}

TEST(PartitionLayoutTest, MissingOrMalformedFileIsOneLineError) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  auto missing = ReadPartitionLayout(fs.get(), "/s");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(), "/s: partitioned store without partitions.json");
  for (const char* text : {"{", "[]", R"({"format":"voxstore-partitions","format_version":1,"partitions":[]})",
                           R"({"format":"voxstore-partitions","format_version":1,"partitions":[3]})",
                           R"({"format":"voxstore-partitions","format_version":2,"partitions":["a"]})",
                           R"({"format":1,"format_version":1,"partitions":["a"]})",
                           R"({"format":"voxstore-partitions","format_version":1e999,"partitions":["a"]})"}) {
    ASSERT_TRUE(WriteFileAtomically(fs.get(), "/s/partitions.json", text).ok());
    auto bad = ReadPartitionLayout(fs.get(), "/s");
    ASSERT_FALSE(bad.ok()) << text;
    EXPECT_EQ(bad.status().message().rfind("/s/partitions.json: ", 0), 0u) << bad.status().message();
    EXPECT_EQ(bad.status().message().find('\n'), std::string::npos);
  }
}

TEST(PartitionLayoutTest, TokensAreExactIntegersInTheStepStats) {
  TimeStepEntry entry;
  EXPECT_FALSE(IngestToken(entry).has_value());
  const uint64_t token = NewIngestToken();
  EXPECT_LT(token, uint64_t{1} << 53);
  entry.stats.extra[kIngestTokenKey] = static_cast<double>(token);
  EXPECT_EQ(IngestToken(entry), token);
  entry.stats.extra[kIngestTokenKey] = 1.5;
  EXPECT_FALSE(IngestToken(entry).has_value());
  EXPECT_NE(NewIngestToken(), NewIngestToken());
}

}  // namespace
}  // namespace voxstore::index
