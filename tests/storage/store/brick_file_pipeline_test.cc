// Brick reads with several requests in flight (BrickReaderOptions::requests_in_flight, and
// ReadRanges across ranges): records arrive in order and equal what was written, bytes read do
// not grow with the depth (prefix continuations are not speculative), and a failure in the middle
// of the pipeline names the file (and chunk) after handing over exactly the records before it.
// ReadRangeViews: views kept after the read (while later reads reuse the pool) still hold the
// records, in every read mode, and a failure leaves the views handed over before it intact.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "storage/base/endian.h"
#include "storage/store/brick_file_reader.h"
#include "storage/store/brick_file_writer.h"
#include "storage/testing_file_system.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

constexpr uint32_t kRecordBytes = 735;  // 89 records per 64 KiB chunk

// Records whose first 8 bytes hold the index.
std::string MakeRecords(uint64_t count) {
  std::string out(count * kRecordBytes, '\0');
  for (uint64_t i = 0; i < count; ++i) {
    for (uint32_t j = 8; j < kRecordBytes; ++j)
      out[i * kRecordBytes + j] = static_cast<char>((i * 31 + j) % 251);
    StoreLE<uint64_t>(out.data() + i * kRecordBytes, i);
  }
  return out;
}

void Write(FileSystem* fs, const std::string& path, const std::string& records, Compression compression) {
  BrickFileOptions options;
  options.compression = compression;
  auto writer = BrickFileWriter::Create(fs, path, kRecordBytes, options);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE((*writer)->Append(records.data(), records.size() / kRecordBytes).ok());
  ASSERT_TRUE((*writer)->Finish().ok());
}

// Reads `ranges` (prefixes: records whose index is below `stop`), concatenating the records.
Result<std::string> ReadAll(const BrickFileReader& reader, const std::vector<RecordRange>& ranges,
                            uint64_t stop, uint64_t* taken) {
  std::string got;
  Result<uint64_t> n = reader.ReadRanges(
      ranges, [&](const char* r) { return LoadLE<uint64_t>(r) < stop; },
      [&](const char* r, size_t count) {
        got.append(r, count * kRecordBytes);
        return Status::Ok();
      });
  if (!n.ok()) return n.status();
  *taken = *n;
  return got;
}

TEST(BrickFilePipelineTest, ReadRangesEqualsTheRecordsOfEveryRangeForAnyDepth) {
  testing::ScratchDir dir;
  const uint64_t count = 6000;
  const std::string records = MakeRecords(count);
  std::mt19937_64 rng(3);
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    const std::string path = dir.File(compression == Compression::kNone ? "raw" : "zstd");
    Write(DefaultFileSystem(), path, records, compression);
    for (int trial = 0; trial < 20; ++trial) {
      // Increasing, possibly adjacent ranges, some of them prefixes, as a query issues them.
      std::vector<RecordRange> ranges;
      const uint64_t stop = rng() % count;
      for (uint64_t at = rng() % 200; at < count; at += rng() % 400) {
        const uint64_t n = std::min<uint64_t>(count - at, rng() % 1500);
        ranges.push_back({at, n, rng() % 3 == 0});
        at += n;
      }
      std::string want;
      uint64_t want_taken = 0;
      for (const RecordRange& r : ranges) {
        const uint64_t n = r.prefix ? std::min(r.count, r.first < stop ? stop - r.first : 0) : r.count;
        want.append(records, r.first * kRecordBytes, n * kRecordBytes);
        want_taken += n;
      }
      uint64_t sync_bytes = 0;
      for (int depth : {1, 3, 8}) {
        for (bool direct : {false, true}) {
          SCOPED_TRACE("depth " + std::to_string(depth) + (direct ? " direct" : " buffered"));
          BrickReaderOptions options;
          options.requests_in_flight = depth;
          auto reader =
              BrickFileReader::Open(DefaultFileSystem(), path, FileOptions{.direct_io = direct}, options);
          ASSERT_TRUE(reader.ok()) << reader.status().message();
          (*reader)->ResetStats();
          uint64_t taken = 0;
          auto got = ReadAll(**reader, ranges, stop, &taken);
          ASSERT_TRUE(got.ok()) << got.status().message();
          ASSERT_TRUE(*got == want) << got->size() << " bytes, want " << want.size();
          EXPECT_EQ(taken, want_taken);
          if (depth == 1 && !direct) sync_bytes = (*reader)->stats().bytes_read;
          if (!direct) {
            EXPECT_EQ((*reader)->stats().bytes_read, sync_bytes);  // nothing speculative
          }
        }
      }
    }
  }
}

TEST(BrickFilePipelineTest, AShortReadInTheMiddleNamesTheFileAfterTheRecordsBeforeIt) {
  auto memory = NewMemoryFileSystem();
  ASSERT_TRUE(memory->CreateDirs("/s").ok());
  const std::string records = MakeRecords(8900);  // 100 chunks
  Write(memory.get(), "/s/bricks", records, Compression::kNone);
  FaultInjectingFileSystem fs(memory.get());
  BrickReaderOptions options;
  options.max_request_bytes = 4 * 65536;  // 4 chunks (356 records) per request, 25 requests
  options.requests_in_flight = 6;
  auto reader = BrickFileReader::Open(&fs, "/s/bricks", {}, options);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  for (uint64_t n : {1, 2, 7, 25}) {  // the nth request (chunks 4n - 4 .. 4n - 1) fails
    fs.ShortReadsCovering("/s/bricks", (*reader)->chunks()[4 * (n - 1)].offset + 100);
    std::string got;
    Status s = (*reader)->ReadRecords(0, 8900, [&](const char* r, size_t count) {
      got.append(r, count * kRecordBytes);
      return Status::Ok();
    });
    ASSERT_FALSE(s.ok()) << "read " << n;
    EXPECT_EQ(s.code(), Status::Code::kIOError);
    EXPECT_EQ(s.message().rfind("/s/bricks: short read at offset ", 0), 0u) << s.message();
    EXPECT_EQ(got.size(), (n - 1) * 356 * kRecordBytes) << "read " << n;
    EXPECT_TRUE(got == records.substr(0, got.size())) << "read " << n;
  }
}

TEST(BrickFilePipelineTest, ACorruptChunkInTheMiddleIsNamedAfterTheChunksBeforeIt) {
  auto memory = NewMemoryFileSystem();
  ASSERT_TRUE(memory->CreateDirs("/s").ok());
  const std::string records = MakeRecords(8900);
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    Write(memory.get(), "/s/bricks", records, compression);
    auto probe = BrickFileReader::Open(memory.get(), "/s/bricks");
    ASSERT_TRUE(probe.ok());
    const ChunkEntry bad = (*probe)->chunks()[57];
    FaultInjectingFileSystem fs(memory.get());
    fs.FlipBit("/s/bricks", bad.offset + bad.stored_bytes / 2, 3);
    BrickReaderOptions options;
    options.requests_in_flight = 8;
    auto reader = BrickFileReader::Open(&fs, "/s/bricks", {}, options);
    ASSERT_TRUE(reader.ok()) << reader.status().message();
    std::string got;
    const std::vector<RecordRange> ranges = {{0, 3000, false}, {3000, 5900, false}};
    Result<uint64_t> n = (*reader)->ReadRanges(ranges, {}, [&](const char* r, size_t count) {
      got.append(r, count * kRecordBytes);
      return Status::Ok();
    });
    ASSERT_FALSE(n.ok());
    EXPECT_EQ(n.status().message(), "/s/bricks: chunk 57 checksum mismatch");
    EXPECT_EQ(got.size(), 57 * 89 * kRecordBytes);
    EXPECT_TRUE(got == records.substr(0, got.size()));
  }
}

TEST(BrickFilePipelineTest, ASinkErrorStopsThePipelineAndIsReturned) {
  testing::ScratchDir dir;
  const std::string records = MakeRecords(8900);
  Write(DefaultFileSystem(), dir.File("bricks"), records, Compression::kNone);
  auto reader =
      BrickFileReader::Open(DefaultFileSystem(), dir.File("bricks"), FileOptions{.direct_io = true});
  ASSERT_TRUE(reader.ok());
  int calls = 0;
  Status s = (*reader)->ReadRecords(0, 8900, [&](const char*, size_t) {
    return ++calls == 40 ? Status::Cancelled("enough") : Status::Ok();
  });
  EXPECT_EQ(s.code(), Status::Code::kCancelled);
  EXPECT_EQ(calls, 40);
}

// Reads `ranges` as views, kept (with their buffers) until the caller drops them.
Result<std::vector<RecordView>> KeepViews(const BrickFileReader& reader,
                                          const std::vector<RecordRange>& ranges, uint64_t stop) {
  std::vector<RecordView> views;
  Result<uint64_t> n = reader.ReadRangeViews(
      ranges, [&](const char* r) { return LoadLE<uint64_t>(r) < stop; },
      [&](RecordView view) {
        views.push_back(std::move(view));
        return Status::Ok();
      });
  if (!n.ok()) return n.status();
  return views;
}

std::string Concatenate(const std::vector<RecordView>& views) {
  std::string out;
  for (const RecordView& v : views) out.append(v.records, v.count * kRecordBytes);
  return out;
}

TEST(BrickFilePipelineTest, ViewsKeptAfterTheReadHoldTheRecordsWhileLaterReadsRun) {
  testing::ScratchDir dir;
  const std::string records = MakeRecords(6000);
  const std::vector<RecordRange> ranges = {{10, 2000, false}, {2100, 900, true}, {3100, 2900, false}};
  const uint64_t stop = 2700;  // the prefix range ends inside its 8th chunk
  const std::string want = records.substr(10 * kRecordBytes, 2000 * kRecordBytes) +
                           records.substr(2100 * kRecordBytes, 600 * kRecordBytes) +
                           records.substr(3100 * kRecordBytes, 2900 * kRecordBytes);
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    const std::string path = dir.File(compression == Compression::kNone ? "raw" : "zstd");
    Write(DefaultFileSystem(), path, records, compression);
    for (const FileOptions& file :
         {FileOptions{}, FileOptions{.direct_io = true}, FileOptions{.use_mmap = true}}) {
      for (int depth : {1, 8}) {
        SCOPED_TRACE(path + " depth " + std::to_string(depth) + (file.direct_io ? " direct" : "") +
                     (file.use_mmap ? " mmap" : ""));
        BrickReaderOptions options;
        options.requests_in_flight = depth;
        auto reader = BrickFileReader::Open(DefaultFileSystem(), path, file, options);
        ASSERT_TRUE(reader.ok()) << reader.status().message();
        auto first = KeepViews(**reader, ranges, stop);
        ASSERT_TRUE(first.ok()) << first.status().message();
        // A second read over other records while the first one's views are held.
        auto second = KeepViews(**reader, {{0, 6000, false}}, 0);
        ASSERT_TRUE(second.ok()) << second.status().message();
        EXPECT_TRUE(Concatenate(*first) == want);
        EXPECT_TRUE(Concatenate(*second) == records);
        for (const RecordView& v : *first) {
          EXPECT_EQ(v.owner == nullptr, file.use_mmap && compression == Compression::kNone);
          if (v.owner != nullptr) {
            EXPECT_GE(v.owner_bytes, v.count * kRecordBytes);
          }
        }
      }
    }
  }
}

TEST(BrickFilePipelineTest, AShortReadLeavesTheViewsBeforeItIntact) {
  auto memory = NewMemoryFileSystem();
  ASSERT_TRUE(memory->CreateDirs("/s").ok());
  const std::string records = MakeRecords(8900);
  Write(memory.get(), "/s/bricks", records, Compression::kNone);
  FaultInjectingFileSystem fs(memory.get());
  BrickReaderOptions options;
  options.max_request_bytes = 4 * 65536;  // 356 records per request
  options.requests_in_flight = 6;
  auto reader = BrickFileReader::Open(&fs, "/s/bricks", {}, options);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  fs.ShortReadsCovering("/s/bricks", (*reader)->chunks()[4 * 9].offset + 100);  // the 10th request
  std::vector<RecordView> views;
  Result<uint64_t> n =
      (*reader)->ReadRangeViews(std::vector<RecordRange>{{0, 8900, false}}, {}, [&](RecordView v) {
        views.push_back(std::move(v));
        return Status::Ok();
      });
  ASSERT_FALSE(n.ok());
  EXPECT_EQ(n.status().message().rfind("/s/bricks: short read at offset ", 0), 0u) << n.status().message();
  fs.ClearFaults();
  ASSERT_TRUE((*reader)->VerifyAll().ok());  // reuses the pool's free buffers
  EXPECT_TRUE(Concatenate(views) == records.substr(0, 9 * 356 * kRecordBytes));
}

TEST(BrickFilePipelineTest, AFaultInAChainedPrefixReadHandsOverThePartsBeforeIt) {
  auto memory = NewMemoryFileSystem();
  ASSERT_TRUE(memory->CreateDirs("/s").ok());
  const std::string records = MakeRecords(8900);
  Write(memory.get(), "/s/bricks", records, Compression::kNone);
  // A prefix of 8000 records is read as 1, 2, 4, 8, ... chunks: chunks [7, 15) are its 4th read.
  const std::vector<RecordRange> ranges = {{0, 8900, true}};
  for (int depth : {1, 6}) {
    for (bool corrupt : {false, true}) {
      SCOPED_TRACE("depth " + std::to_string(depth) + (corrupt ? " corrupt" : " short read"));
      FaultInjectingFileSystem short_reads(memory.get());
      FaultInjectingFileSystem flips(memory.get());
      auto probe = BrickFileReader::Open(memory.get(), "/s/bricks");
      ASSERT_TRUE(probe.ok());
      const ChunkEntry bad = (*probe)->chunks()[9];
      if (corrupt)
        flips.FlipBit("/s/bricks", bad.offset + 10, 1);
      else
        short_reads.ShortReadsCovering("/s/bricks", (*probe)->chunks()[7].offset + 100);
      BrickReaderOptions options;
      options.requests_in_flight = depth;
      auto reader = BrickFileReader::Open(corrupt ? static_cast<FileSystem*>(&flips) : &short_reads,
                                          "/s/bricks", {}, options);
      ASSERT_TRUE(reader.ok()) << reader.status().message();
      uint64_t taken = 0;
      std::string got;
      Result<uint64_t> n = (*reader)->ReadRanges(
          ranges, [&](const char* r) { return LoadLE<uint64_t>(r) < 8000; },
          [&](const char* r, size_t count) {
            got.append(r, count * kRecordBytes);
            taken += count;
            return Status::Ok();
          });
      ASSERT_FALSE(n.ok());
      if (corrupt) {
        EXPECT_EQ(n.status().message(), "/s/bricks: chunk 9 checksum mismatch");
        EXPECT_EQ(taken, 9u * 89);
      } else {
        EXPECT_EQ(n.status().message().rfind("/s/bricks: short read at offset ", 0), 0u)
            << n.status().message();
        EXPECT_EQ(taken, 7u * 89);
      }
      EXPECT_TRUE(got == records.substr(0, got.size()));
    }
  }
}

}  // namespace
}  // namespace voxstore
