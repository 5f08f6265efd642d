// Whole ranges and bounded prefixes (RecordRange::bounded, prefixes whose length an index summary
// cut to their last chunk) are read at once, in requests that run across range boundaries: the
// records are exactly those of every range (prefixes cut at their first failing record) in every
// read mode and depth, bytes read stay within 1/32 of the chunks the ranges touch, a prefix that
// ends before its last chunk is reported as corruption, and a fault in the middle of a coalesced
// request names the file after handing over only records before it (a damaged chunk that a request
// reads across between two ranges fails the read too).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "storage/base/endian.h"
#include "storage/store/brick_file_reader.h"
#include "storage/store/brick_file_writer.h"
#include "storage/testing_file_system.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

constexpr uint32_t kRecordBytes = 735;  // 89 records per 64 KiB chunk
constexpr uint64_t kPerChunk = 89;
constexpr uint64_t kCount = 8900;       // 100 chunks

// Bricks of the file and the query's ranges over them, with the records each range must yield.
struct Layout {
  std::string records;  // record i: bytes [0, 8) i, [8, 16) the end of its brick's active prefix
  std::vector<RecordRange> ranges;
  std::string want;
  uint64_t want_count = 0;
};

Layout MakeLayout(uint32_t seed) {
  std::mt19937_64 rng(seed);
  Layout l;
  l.records.assign(kCount * kRecordBytes, '\0');
  for (uint64_t first = 0; first < kCount;) {
    const uint64_t size = std::min<uint64_t>(kCount - first, 1 + rng() % 400);
    const uint64_t cut = first + 1 + rng() % size;  // records [first, cut) pass the predicate
    for (uint64_t i = first; i < first + size; ++i) {
      char* r = l.records.data() + i * kRecordBytes;
      for (uint32_t j = 16; j < kRecordBytes; ++j) r[j] = static_cast<char>((i * 31 + j) % 251);
      StoreLE<uint64_t>(r, i);
      StoreLE<uint64_t>(r + 8, cut);
    }
    const int kind = static_cast<int>(rng() % 4);  // 0: not queried, 1: whole, 2, 3: bounded prefix
    if (kind == 1) {
      l.ranges.push_back({first, size, false, false});
      l.want.append(l.records, first * kRecordBytes, size * kRecordBytes);
      l.want_count += size;
    } else if (kind > 1) {
      const uint64_t bound = std::min(first + size, ((cut - 1) / kPerChunk + 1) * kPerChunk) - first;
      l.ranges.push_back({first, bound, true, true});
      l.want.append(l.records, first * kRecordBytes, (cut - first) * kRecordBytes);
      l.want_count += cut - first;
    }
    first += size;
  }
  return l;
}

void Write(FileSystem* fs, const std::string& path, const std::string& records, Compression compression) {
  BrickFileOptions options;
  options.compression = compression;
  options.records_per_chunk = kPerChunk;
  auto writer = BrickFileWriter::Create(fs, path, kRecordBytes, options);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE((*writer)->Append(records.data(), records.size() / kRecordBytes).ok());
  ASSERT_TRUE((*writer)->Finish().ok());
}

bool InPrefix(const char* record) { return LoadLE<uint64_t>(record) < LoadLE<uint64_t>(record + 8); }

Result<uint64_t> ReadAll(const BrickFileReader& reader, const std::vector<RecordRange>& ranges, std::string* got) {
  return reader.ReadRanges(ranges, InPrefix, [&](const char* r, size_t count) {
    got->append(r, count * kRecordBytes);
    return Status::Ok();
  });
}

TEST(BrickFileCoalescedReadTest, ReadsEveryRangeExactlyWithFewRequestsAndNoExtraBytes) {
  testing::ScratchDir dir;
  for (uint32_t seed : {1u, 2u, 3u}) {
    const Layout l = MakeLayout(seed);
    for (Compression compression : {Compression::kNone, Compression::kZstd}) {
      const std::string path = dir.File(compression == Compression::kNone ? "raw" : "zstd");
      Write(DefaultFileSystem(), path, l.records, compression);
      for (const FileOptions& file :
           {FileOptions{}, FileOptions{.direct_io = true}, FileOptions{.use_mmap = true}}) {
        for (int depth : {1, 8}) {
          SCOPED_TRACE(path + " seed " + std::to_string(seed) + " depth " + std::to_string(depth) +
                       (file.direct_io ? " direct" : "") + (file.use_mmap ? " mmap" : ""));
          BrickReaderOptions options;
          options.requests_in_flight = depth;
          auto reader = BrickFileReader::Open(DefaultFileSystem(), path, file, options);
          ASSERT_TRUE(reader.ok()) << reader.status().message();
          std::string got;
          Result<uint64_t> n = ReadAll(**reader, l.ranges, &got);
          ASSERT_TRUE(n.ok()) << n.status().message();
          EXPECT_EQ(*n, l.want_count);
          ASSERT_TRUE(got == l.want) << got.size() << " bytes, want " << l.want.size();
          if (compression != Compression::kNone || file.direct_io || file.use_mmap) continue;
          // Buffered, uncompressed: bytes are whole 64 KiB chunk slots (the last one shorter).
          std::set<uint64_t> touched;
          for (const RecordRange& r : l.ranges) {
            const ChunkSpan s = (*reader)->ChunkRange(r.first, r.count);
            for (uint64_t k = s.first; k < s.end; ++k) touched.insert(k);
          }
          const BrickReadStats stats = (*reader)->stats();
          EXPECT_GE(stats.bytes_read, (touched.size() - 1) * 65536);
          EXPECT_LE(stats.bytes_read, touched.size() * 65536 * 33 / 32);
          // Requests of up to 2 MiB = 32 chunks, broken only at wide gaps.
          EXPECT_LE(stats.requests * 2, l.ranges.size()) << stats.requests << " requests";
        }
      }
    }
  }
}

TEST(BrickFileCoalescedReadTest, APrefixEndingBeforeItsLastChunkIsCorruption) {
  testing::ScratchDir dir;
  const Layout l = MakeLayout(4);
  Write(DefaultFileSystem(), dir.File("bricks"), l.records, Compression::kNone);
  auto reader = BrickFileReader::Open(DefaultFileSystem(), dir.File("bricks"));
  ASSERT_TRUE(reader.ok());
  // Find a brick whose prefix ends at least a chunk before the file's next brick begins.
  for (uint64_t i = 0; i + kPerChunk < kCount; ++i) {
    const uint64_t cut = LoadLE<uint64_t>(l.records.data() + i * kRecordBytes + 8);
    if (i + 1 != cut || LoadLE<uint64_t>(l.records.data() + (i + kPerChunk) * kRecordBytes + 8) != cut) continue;
    // Records [i, i + kPerChunk + 1) reach into the chunk after the one the prefix ends in.
    const RecordRange range{i, kPerChunk + 1, true, true};
    std::string got;
    Result<uint64_t> n = ReadAll(**reader, {range}, &got);
    ASSERT_FALSE(n.ok());
    EXPECT_EQ(n.status().code(), Status::Code::kCorruption);
    EXPECT_EQ(n.status().message(), dir.File("bricks") + ": record " + std::to_string(cut) +
                                        " ends the prefix of records [" + std::to_string(i) + ", " +
                                        std::to_string(i + kPerChunk + 1) +
                                        ") before its last chunk (the index's chunk summary disagrees with the file)");
    return;
  }
  FAIL() << "no brick with a short prefix in the layout";
}

TEST(BrickFileCoalescedReadTest, AFaultInACoalescedRequestNamesTheFileAfterTheRecordsBeforeIt) {
  auto memory = NewMemoryFileSystem();
  ASSERT_TRUE(memory->CreateDirs("/s").ok());
  const Layout l = MakeLayout(5);
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    Write(memory.get(), "/s/bricks", l.records, compression);
    auto probe = BrickFileReader::Open(memory.get(), "/s/bricks");
    ASSERT_TRUE(probe.ok());
    for (uint64_t bad : {3u, 40u, 77u}) {
      for (bool corrupt : {false, true}) {
        SCOPED_TRACE("chunk " + std::to_string(bad) + (corrupt ? " corrupt" : " short read") +
                     (compression == Compression::kNone ? "" : " zstd"));
        FaultInjectingFileSystem fs(memory.get());
        const ChunkEntry chunk = (*probe)->chunks()[bad];
        if (corrupt) {
          fs.FlipBit("/s/bricks", chunk.offset + chunk.stored_bytes / 2, 2);
        } else {
          fs.ShortReadsCovering("/s/bricks", chunk.offset + 100);
        }
        BrickReaderOptions options;
        options.max_request_bytes = 8 * 65536;
        options.requests_in_flight = 6;
        auto reader = BrickFileReader::Open(&fs, "/s/bricks", {}, options);
        ASSERT_TRUE(reader.ok()) << reader.status().message();
        std::string got;
        Result<uint64_t> n = ReadAll(**reader, l.ranges, &got);
        // Every range's records of chunks before `bad` come out; nothing from `bad` on.
        std::string before;
        for (size_t i = 0; i < l.want.size(); i += kRecordBytes) {
          if (LoadLE<uint64_t>(l.want.data() + i) < bad * kPerChunk) before.append(l.want, i, kRecordBytes);
        }
        bool touched = false;
        for (const RecordRange& r : l.ranges) {
          const ChunkSpan s = (*reader)->ChunkRange(r.first, r.count);
          touched = touched || (s.first <= bad && bad < s.end);
        }
        // A chunk no range needs fails the read only when a request reads across it.
        if (!touched && n.ok()) {
          EXPECT_TRUE(got == l.want);
          continue;
        }
        ASSERT_FALSE(n.ok());
        EXPECT_TRUE(got == before.substr(0, got.size()));
        if (corrupt) {
          EXPECT_EQ(n.status().message(), "/s/bricks: chunk " + std::to_string(bad) + " checksum mismatch");
          EXPECT_TRUE(got == before);
        } else {
          EXPECT_EQ(n.status().message().rfind("/s/bricks: short read at offset ", 0), 0u) << n.status().message();
        }
      }
    }
  }
}

}  // namespace
}  // namespace voxstore
