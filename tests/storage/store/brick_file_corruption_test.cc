// Damaged brick files give the one-line error that names the file and the damaged part, never a
// crash and never wrong records: truncation, a bit flip anywhere, short reads, crafted footers.
#include <gtest/gtest.h>

#include <random>

#include "storage/store/brick_file_reader.h"
#include "storage/store/brick_file_writer.h"
#include "storage/testing_file_system.h"

namespace voxstore {
namespace {

constexpr uint32_t kRecordBytes = 24;
constexpr uint64_t kRecords = 30;
constexpr uint32_t kPerChunk = 4;  // 8 chunks, the last with 2 records
const char kPath[] = "/s/bricks";

std::string Records() {
  std::string out(kRecords * kRecordBytes, '\0');
  std::mt19937 rng(7);
  for (char& c : out) c = static_cast<char>(rng() % 5);
  return out;
}

class BrickCorruptionTest : public ::testing::TestWithParam<Compression> {
 protected:
  void SetUp() override {
    ASSERT_TRUE(base_->CreateDirs("/s").ok());
    BrickFileOptions options;
    options.records_per_chunk = kPerChunk;
    options.compression = GetParam();
    auto writer = BrickFileWriter::Create(base_.get(), kPath, kRecordBytes, options);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->Append(records_.data(), kRecords).ok());
    ASSERT_TRUE((*writer)->Finish().ok());
    auto bytes = ReadFileToString(base_.get(), kPath);
    ASSERT_TRUE(bytes.ok());
    bytes_ = *bytes;
    auto reader = BrickFileReader::Open(base_.get(), kPath);
    ASSERT_TRUE(reader.ok());
    chunks_ = (*reader)->chunks();
    ASSERT_EQ(chunks_.size(), 8u);
  }

  // Replaces the file with `bytes` and returns Open's error message ("" when it opens).
  std::string OpenError(const std::string& bytes) {
    auto file = base_->NewWritableFile(kPath);
    EXPECT_TRUE(file.ok());
    EXPECT_TRUE((*file)->Append(bytes.data(), bytes.size()).ok());
    EXPECT_TRUE((*file)->Close().ok());
    auto reader = BrickFileReader::Open(base_.get(), kPath);
    return reader.ok() ? "" : reader.status().message();
  }

  // The message expected after flipping a bit of byte `offset` ("" for padding).
  std::string ExpectedFlipError(uint64_t offset) const {
    const std::string p = std::string(kPath) + ": ";
    const uint64_t table = bytes_.size() - kBrickFooterBytes - chunks_.size() * kChunkEntryBytes;
    const uint64_t footer = bytes_.size() - kBrickFooterBytes;
    if (offset < 8) return p + "not a voxstore brick file (bad magic)";
    if (offset < kBrickHeaderBytes) return p + "header checksum mismatch";
    if (offset >= footer + 64) return p + "truncated (no footer in its " + std::to_string(bytes_.size()) + " bytes)";
    if (offset >= footer) return p + "footer checksum mismatch";
    if (offset >= table) return p + "chunk table checksum mismatch";
    for (size_t k = 0; k < chunks_.size(); ++k) {
      if (offset >= chunks_[k].offset && offset < chunks_[k].offset + chunks_[k].stored_bytes) {
        return p + "chunk " + std::to_string(k) + " checksum mismatch";
      }
    }
    return "";
  }

  std::unique_ptr<FileSystem> base_ = NewMemoryFileSystem();
  std::string records_ = Records();
  std::string bytes_;
  std::vector<ChunkEntry> chunks_;
};

TEST_P(BrickCorruptionTest, EveryTruncationIsNamed) {
  for (uint64_t n : {uint64_t{0}, uint64_t{1}, uint64_t{7}, uint64_t{8}, uint64_t{63}, uint64_t{64}, uint64_t{100},
                     bytes_.size() / 2, bytes_.size() - kBrickFooterBytes - 1, bytes_.size() - kBrickFooterBytes,
                     bytes_.size() - 1}) {
    const std::string want = n < 8 ? std::string(kPath) + ": not a voxstore brick file (bad magic)"
                                   : std::string(kPath) + ": truncated (no footer in its " + std::to_string(n) + " bytes)";
    EXPECT_EQ(OpenError(bytes_.substr(0, n)), want) << n << " bytes";
  }
}

TEST_P(BrickCorruptionTest, AMissingMiddleIsNamedByTheFootersSize) {
  std::string cut = bytes_;
  cut.erase(chunks_[1].offset, chunks_[1].stored_bytes);
  EXPECT_EQ(OpenError(cut), std::string(kPath) + ": truncated (footer says " + std::to_string(bytes_.size()) +
                                " bytes, file has " + std::to_string(cut.size()) + ")");
}

TEST_P(BrickCorruptionTest, ABitFlipAnywhereIsCaughtWhereItLies) {
  FaultInjectingFileSystem fs(base_.get());
  int flips = 0;
  for (uint64_t offset = 0; offset < bytes_.size(); ++offset) {
    const std::string want = ExpectedFlipError(offset);
    if (want.empty() && offset % 61 != 0) continue;  // sample the zero padding
    ++flips;
    fs.ClearFaults();
    fs.FlipBit(kPath, offset, static_cast<int>(offset % 8));
    auto reader = BrickFileReader::Open(&fs, kPath);
    std::string error = reader.ok() ? "" : reader.status().message();
    std::string got;
    if (reader.ok()) {
      Status s = (*reader)->ReadRecords(0, kRecords, [&](const char* r, size_t n) {
        got.append(r, n * kRecordBytes);
        return Status::Ok();
      });
      error = s.message();
      EXPECT_EQ((*reader)->VerifyAll().message(), error) << "offset " << offset;
      if (s.ok()) {
        EXPECT_EQ(got, records_) << "offset " << offset;  // never silently wrong
      }
    }
    ASSERT_EQ(error, want) << "offset " << offset;
  }
  EXPECT_GT(flips, 400);
}

TEST_P(BrickCorruptionTest, ShortReadsAreIOErrors) {
  FaultInjectingFileSystem fs(base_.get());
  fs.ShortReads(kPath, 10);
  auto failed = BrickFileReader::Open(&fs, kPath);
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.status().code(), Status::Code::kIOError);
  EXPECT_EQ(failed.status().message(), std::string(kPath) + ": short read at offset 0 (got 10 of 64 bytes)");

  fs.ClearFaults();
  auto reader = BrickFileReader::Open(&fs, kPath);
  ASSERT_TRUE(reader.ok());
  fs.ShortReads(kPath, 10);
  Status s = (*reader)->ReadRecords(0, kRecords, [](const char*, size_t) { return Status::Ok(); });
  EXPECT_EQ(s.code(), Status::Code::kIOError);
  EXPECT_NE(s.message().find("short read"), std::string::npos);
}

TEST_P(BrickCorruptionTest, CraftedFootersAndHeadersAreRejected) {
  const uint64_t at = bytes_.size() - kBrickFooterBytes;
  auto footer = DecodeBrickFooter(bytes_.data() + at);
  ASSERT_TRUE(footer.ok());

  BrickFooter more = *footer;
  more.record_count += 1000;  // claims chunks the table does not hold
  std::string bad = bytes_;
  EncodeBrickFooter(more, bad.data() + at);
  EXPECT_NE(OpenError(bad).find(std::string(kPath) + ": footer inconsistent"), std::string::npos);

  BrickFooter zero = *footer;
  zero.layout.records_per_chunk = 0;
  bad = bytes_;
  EncodeBrickFooter(zero, bad.data() + at);
  EXPECT_EQ(OpenError(bad), std::string(kPath) + ": header disagrees with footer");

  BrickLayout layout = footer->layout;
  layout.records_per_chunk = 0;
  bad = bytes_;
  EncodeBrickHeader(layout, bad.data());
  EncodeBrickFooter(zero, bad.data() + at);
  EXPECT_NE(OpenError(bad).find("footer inconsistent"), std::string::npos);

  BrickFooter newer = *footer;
  newer.format_version = 2;
  bad = bytes_;
  EncodeBrickFooter(newer, bad.data() + at);
  EXPECT_EQ(OpenError(bad), std::string(kPath) + ": format version 2 is not supported (expected 1)");
}

TEST_P(BrickCorruptionTest, FilesThatAreNotBrickFilesAreNamed) {
  std::mt19937 rng(3);
  std::string garbage(5000, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  EXPECT_EQ(OpenError(garbage), std::string(kPath) + ": not a voxstore brick file (bad magic)");
  EXPECT_EQ(OpenError(""), std::string(kPath) + ": not a voxstore brick file (bad magic)");
  EXPECT_EQ(OpenError(bytes_.substr(0, 64) + garbage),
            std::string(kPath) + ": truncated (no footer in its 5064 bytes)");
}

INSTANTIATE_TEST_SUITE_P(Compressions, BrickCorruptionTest,
                         ::testing::Values(Compression::kNone, Compression::kZstd));

}  // namespace
}  // namespace voxstore
