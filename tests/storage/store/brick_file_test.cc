// Round trips of brick files: every record range and prefix read back equals what was written,
// in every read mode, with and without compression; reads are few, long and sequential.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <thread>

#include "storage/base/endian.h"
#include "storage/store/brick_file_reader.h"
#include "storage/store/brick_file_writer.h"
#include "storage/testing_file_system.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

enum class Mode { kBuffered, kDirect, kMmap };

FileOptions OptionsFor(Mode mode) {
  FileOptions o;
  o.direct_io = mode == Mode::kDirect;
  o.use_mmap = mode == Mode::kMmap;
  return o;
}

// Records whose first 8 bytes (when there are 8) hold the index, then low-entropy bytes.
std::string MakeRecords(uint64_t count, uint32_t record_bytes, uint64_t seed) {
  std::string out(count * record_bytes, '\0');
  std::mt19937_64 rng(seed);
  for (uint64_t i = 0; i < count; ++i) {
    char* r = out.data() + i * record_bytes;
    for (uint32_t j = 0; j < record_bytes; ++j) r[j] = static_cast<char>((j / 16 + i) % 7 + (rng() % 3));
    if (record_bytes >= 8) StoreLE<uint64_t>(r, i);
  }
  return out;
}

std::unique_ptr<BrickFileReader> WriteAndOpen(FileSystem* fs, const std::string& path, const std::string& records,
                                              uint32_t record_bytes, const BrickFileOptions& options, Mode mode,
                                              BrickReaderOptions reader_options = {}) {
  auto writer = BrickFileWriter::Create(fs, path, record_bytes, options);
  EXPECT_TRUE(writer.ok()) << writer.status().message();
  if (!writer.ok()) return nullptr;
  // Append in uneven pieces so chunks straddle Append calls.
  const uint64_t count = records.size() / record_bytes;
  for (uint64_t at = 0, piece = 1; at < count; at += piece, piece = piece * 3 % 97 + 1) {
    piece = std::min(piece, count - at);
    EXPECT_TRUE((*writer)->Append(records.data() + at * record_bytes, piece).ok());
  }
  auto summary = (*writer)->Finish();
  EXPECT_TRUE(summary.ok()) << summary.status().message();
  auto reader = BrickFileReader::Open(fs, path, OptionsFor(mode), reader_options);
  EXPECT_TRUE(reader.ok()) << reader.status().message();
  if (!reader.ok()) return nullptr;
  EXPECT_EQ(summary->records, count);
  EXPECT_EQ(summary->raw_bytes, records.size());
  EXPECT_EQ(summary->file_bytes, (*reader)->file_size());
  EXPECT_EQ(summary->chunks, (*reader)->chunks().size());
  return std::move(*reader);
}

// Records [first, first + count) through ReadRecords, checking the sink's batches.
std::string ReadRange(const BrickFileReader& reader, uint64_t first, uint64_t count) {
  std::string got;
  Status s = reader.ReadRecords(first, count, [&](const char* records, size_t n) {
    EXPECT_GE(n, 1u);
    EXPECT_LE(n, reader.records_per_chunk());
    got.append(records, n * reader.record_bytes());
    return Status::Ok();
  });
  EXPECT_TRUE(s.ok()) << s.message();
  return got;
}

struct Case {
  uint32_t record_bytes;
  uint64_t count;
  uint32_t records_per_chunk;  // 0: default
};

class BrickFileRoundTripTest : public ::testing::TestWithParam<std::tuple<Compression, Mode>> {};

TEST_P(BrickFileRoundTripTest, EveryRangeAndPrefixReadsBackWhatWasWritten) {
  const auto [compression, mode] = GetParam();
  testing::ScratchDir dir;
  std::mt19937_64 rng(42);
  std::vector<Case> cases = {{735, 0, 0}, {735, 1, 0}, {735, 89, 0}, {735, 90, 0}, {1, 100000, 0},
                             {8, 1000, 1}, {13, 500, 7}, {5000, 50, 3}, {1466, 700, 0}};
  for (int i = 0; i < 4; ++i) {
    cases.push_back({static_cast<uint32_t>(8 + rng() % 3000), rng() % 800, static_cast<uint32_t>(rng() % 40)});
  }
  int file = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE("record_bytes " + std::to_string(c.record_bytes) + ", count " + std::to_string(c.count) +
                 ", per chunk " + std::to_string(c.records_per_chunk));
    const std::string records = MakeRecords(c.count, c.record_bytes, file);
    BrickFileOptions options;
    options.compression = compression;
    options.records_per_chunk = c.records_per_chunk;
    auto reader = WriteAndOpen(DefaultFileSystem(), dir.File("bricks" + std::to_string(file++)), records,
                               c.record_bytes, options, mode);
    ASSERT_NE(reader, nullptr);
    EXPECT_EQ(reader->record_count(), c.count);
    EXPECT_EQ(reader->compression(), compression);
    EXPECT_EQ(ReadRange(*reader, 0, c.count), records);
    EXPECT_TRUE(reader->VerifyAll().ok());
    for (int r = 0; r < 25 && c.count > 0; ++r) {
      const uint64_t first = rng() % c.count;
      const uint64_t count = rng() % (c.count - first + 1);
      ASSERT_EQ(ReadRange(*reader, first, count),
                records.substr(first * c.record_bytes, count * c.record_bytes));
    }
    if (c.record_bytes < 8) continue;
    for (int r = 0; r < 10 && c.count > 0; ++r) {  // prefixes: records while index < stop
      const uint64_t first = rng() % c.count;
      const uint64_t max_count = rng() % (c.count - first + 1);
      const uint64_t stop = first + rng() % (c.count - first + 1);
      std::string got;
      auto taken = reader->ReadRecordsWhile(
          first, max_count, [&](const char* rec) { return LoadLE<uint64_t>(rec) < stop; },
          [&](const char* recs, size_t n) {
            got.append(recs, n * c.record_bytes);
            return Status::Ok();
          });
      ASSERT_TRUE(taken.ok()) << taken.status().message();
      const uint64_t want = std::min(max_count, stop - first);
      ASSERT_EQ(*taken, want);
      ASSERT_EQ(got, records.substr(first * c.record_bytes, want * c.record_bytes));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, BrickFileRoundTripTest,
                         ::testing::Combine(::testing::Values(Compression::kNone, Compression::kZstd),
                                            ::testing::Values(Mode::kBuffered, Mode::kDirect, Mode::kMmap)));

TEST(BrickFileTest, WorksOnTheMemoryFileSystem) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  const std::string records = MakeRecords(1000, 735, 1);
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    BrickFileOptions options;
    options.compression = compression;
    auto reader = WriteAndOpen(fs.get(), "/s/bricks", records, 735, options, Mode::kDirect);
    ASSERT_NE(reader, nullptr);
    EXPECT_EQ(ReadRange(*reader, 0, 1000), records);
    EXPECT_EQ(ReadRange(*reader, 333, 222), records.substr(333 * 735, 222 * 735));
  }
}

TEST(BrickFileTest, DefaultChunksAreAbout64KiBAndUncompressedOnesStartOn4KiB) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  auto reader = WriteAndOpen(fs.get(), "/s/bricks", MakeRecords(1000, 735, 2), 735, {}, Mode::kBuffered);
  ASSERT_NE(reader, nullptr);
  EXPECT_EQ(reader->records_per_chunk(), 89u);  // floor(65536 / 735)
  EXPECT_EQ(reader->chunks().size(), 12u);      // ceil(1000 / 89)
  for (const ChunkEntry& c : reader->chunks()) EXPECT_EQ(c.offset % 4096, 0u);
}

TEST(BrickFileTest, ZstdShrinksCompressibleRecords) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  BrickFileOptions options;
  options.compression = Compression::kZstd;
  const std::string records(2000 * 735, '\7');
  auto reader = WriteAndOpen(fs.get(), "/s/bricks", records, 735, options, Mode::kBuffered);
  ASSERT_NE(reader, nullptr);
  EXPECT_LT(reader->file_size(), records.size() / 50);
  EXPECT_EQ(ReadRange(*reader, 0, 2000), records);
}

// Offsets of consecutive requests follow each other: one sequential sweep. Requests in flight
// may reach the file system in any order, so they are compared sorted by offset.
void ExpectSequential(std::vector<ReadRecord> reads) {
  std::sort(reads.begin(), reads.end(), [](const ReadRecord& a, const ReadRecord& b) { return a.offset < b.offset; });
  for (size_t i = 1; i < reads.size(); ++i) {
    EXPECT_GE(reads[i].offset, reads[i - 1].offset + reads[i - 1].length) << "request " << i;
    EXPECT_LE(reads[i].offset, reads[i - 1].offset + reads[i - 1].length + 4096) << "request " << i;
  }
}

TEST(BrickFileTest, RangeReadIsAFewLongSequentialRequests) {
  testing::ScratchDir dir;
  const std::string path = dir.File("bricks");
  const std::string records = MakeRecords(4000, 735, 3);  // 45 chunks of 89 records, ~2.9 MB
  RecordingFileSystem fs(DefaultFileSystem());
  BrickReaderOptions reader_options;
  reader_options.max_request_bytes = 1 << 20;
  auto reader = WriteAndOpen(&fs, path, records, 735, {}, Mode::kDirect, reader_options);
  ASSERT_NE(reader, nullptr);
  fs.Clear();
  reader->ResetStats();
  EXPECT_EQ(ReadRange(*reader, 100, 3800), records.substr(100 * 735, 3800 * 735));
  const std::vector<ReadRecord> reads = fs.ReadsOf(path);
  const ChunkSpan span = reader->ChunkRange(100, 3800);  // chunks 1 .. 43
  const ChunkEntry& last = reader->chunks()[span.end - 1];
  const uint64_t span_bytes = last.offset + last.stored_bytes - reader->chunks()[span.first].offset;
  ASSERT_EQ(reads.size(), 3u);  // 16 chunks of 64 KiB fit in each 1 MiB request: 16 + 16 + 11
  ExpectSequential(reads);
  auto probe = DefaultFileSystem()->NewReadableFile(path, OptionsFor(Mode::kDirect));
  ASSERT_TRUE(probe.ok());
  uint64_t total = 0;
  for (const ReadRecord& r : reads) {
    EXPECT_LE(r.length, (1u << 20) + 4096);
    if ((*probe)->alignment() > 1) {
      EXPECT_EQ(r.offset % 4096, 0u);  // direct reads are aligned
    }
    total += r.length;
  }
  EXPECT_LE(total, span_bytes + 8192);
  EXPECT_EQ(reader->stats().requests, reads.size());
  EXPECT_EQ(reader->stats().bytes_read, total);
  EXPECT_EQ(reader->stats().chunks, span.size());
}

TEST(BrickFileTest, PrefixReadGrowsRequestsAndStopsSoonAfterThePrefix) {
  auto base = NewMemoryFileSystem();
  ASSERT_TRUE(base->CreateDirs("/s").ok());
  RecordingFileSystem fs(base.get());
  const std::string records = MakeRecords(5000, 735, 4);  // 57 chunks
  auto reader = WriteAndOpen(&fs, "/s/bricks", records, 735, {}, Mode::kBuffered);
  ASSERT_NE(reader, nullptr);
  fs.Clear();
  const uint64_t stop = 1000;  // 12 chunks hold the prefix
  auto taken = reader->ReadRecordsWhile(
      0, 5000, [&](const char* rec) { return LoadLE<uint64_t>(rec) < stop; },
      [](const char*, size_t) { return Status::Ok(); });
  ASSERT_TRUE(taken.ok());
  EXPECT_EQ(*taken, stop);
  const auto reads = fs.reads();
  EXPECT_EQ(reads.size(), 4u);  // 1 + 2 + 4 + 8 chunks
  ExpectSequential(reads);
  EXPECT_EQ(reader->stats().chunks, 12u);  // stops at the chunk where the prefix ends
}

TEST(BrickFileTest, SinkErrorStopsTheRead) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  auto reader = WriteAndOpen(fs.get(), "/s/bricks", MakeRecords(1000, 100, 5), 100, {}, Mode::kBuffered);
  ASSERT_NE(reader, nullptr);
  int calls = 0;
  Status s = reader->ReadRecords(0, 1000, [&](const char*, size_t) {
    return ++calls == 2 ? Status::Cancelled("enough") : Status::Ok();
  });
  EXPECT_EQ(s.code(), Status::Code::kCancelled);
  EXPECT_EQ(calls, 2);
}

TEST(BrickFileTest, RangeOutsideTheFileIsAnError) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  auto reader = WriteAndOpen(fs.get(), "/s/bricks", MakeRecords(10, 100, 6), 100, {}, Mode::kBuffered);
  ASSERT_NE(reader, nullptr);
  auto sink = [](const char*, size_t) { return Status::Ok(); };
  Status s = reader->ReadRecords(5, 6, sink);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(), "/s/bricks: records [5, 11) outside its 10 records");
  EXPECT_FALSE(reader->ReadRecords(UINT64_MAX, 2, sink).ok());
  EXPECT_TRUE(reader->ReadRecords(10, 0, sink).ok());
}

TEST(BrickFileTest, ChunkRangeCoversExactlyTheChunksOfTheRecords) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  BrickFileOptions options;
  options.records_per_chunk = 7;
  auto reader = WriteAndOpen(fs.get(), "/s/bricks", MakeRecords(100, 16, 7), 16, options, Mode::kBuffered);
  ASSERT_NE(reader, nullptr);
  for (uint64_t first = 0; first < 100; ++first) {
    for (uint64_t count = 0; first + count <= 100; ++count) {
      const ChunkSpan span = reader->ChunkRange(first, count);
      for (uint64_t c = 0; c < reader->chunks().size(); ++c) {
        const bool holds = count > 0 && c * 7 < first + count && first < c * 7 + 7;
        ASSERT_EQ(holds, c >= span.first && c < span.end) << first << " " << count << " " << c;
      }
    }
  }
}

TEST(BrickFileTest, ConcurrentReadersSeeTheRightRecords) {
  testing::ScratchDir dir;
  const std::string records = MakeRecords(3000, 300, 8);
  BrickFileOptions options;
  options.compression = Compression::kZstd;
  auto reader = WriteAndOpen(DefaultFileSystem(), dir.File("bricks"), records, 300, options, Mode::kDirect);
  ASSERT_NE(reader, nullptr);
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937_64 rng(t);
      for (int i = 0; i < 50; ++i) {
        const uint64_t first = rng() % 3000, count = rng() % (3000 - first + 1);
        std::string got;
        Status s = reader->ReadRecords(first, count, [&](const char* r, size_t n) {
          got.append(r, n * 300);
          return Status::Ok();
        });
        if (!s.ok() || got != records.substr(first * 300, count * 300)) ++mismatches;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(BrickFileWriterTest, RejectsBadOptions) {
  auto fs = NewMemoryFileSystem();
  ASSERT_TRUE(fs->CreateDirs("/s").ok());
  EXPECT_FALSE(BrickFileWriter::Create(fs.get(), "/s/b", 0).ok());
  BrickFileOptions huge;
  huge.records_per_chunk = 1 << 30;
  EXPECT_FALSE(BrickFileWriter::Create(fs.get(), "/s/b", 735, huge).ok());
  BrickFileOptions level;
  level.compression = Compression::kZstd;
  level.zstd_level = 1000;
  auto w = BrickFileWriter::Create(fs.get(), "/s/b", 735, level);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.status().message().find("zstd level 1000"), std::string::npos);
}

TEST(BrickFileWriterTest, AFailedAppendFailsEveryLaterCall) {
  auto base = NewMemoryFileSystem();
  ASSERT_TRUE(base->CreateDirs("/s").ok());
  FaultInjectingFileSystem fs(base.get());
  auto writer = BrickFileWriter::Create(&fs, "/s/b", 100, {.records_per_chunk = 2});
  ASSERT_TRUE(writer.ok());
  fs.FailNthWrite(1);
  const std::string records = MakeRecords(10, 100, 9);
  EXPECT_FALSE((*writer)->Append(records.data(), 10).ok());
  EXPECT_FALSE((*writer)->Append(records.data(), 1).ok());
  EXPECT_FALSE((*writer)->Finish().ok());
  EXPECT_FALSE(BrickFileReader::Open(base.get(), "/s/b").ok());
}

}  // namespace
}  // namespace voxstore
