// BrickFileReader: reads record ranges of a brick file (storage/store/brick_format.h,
// docs/store_format.md) with long sequential reads, verifying every chunk's checksum.
//
// Open() reads and verifies the header, footer and chunk table; a damaged file gives a one-line
// error naming it ("<path>: chunk 17 checksum mismatch", "<path>: truncated (no footer in its 812
// bytes)"). ReadRecords() fetches the chunks covering a record range, coalescing adjacent chunks
// into requests of up to BrickReaderOptions::max_request_bytes, and hands the requested records to
// a sink in order. ReadRecordsWhile() reads a prefix (the active metacells at the front of a brick,
// §4.3 case 2), stopping at the first record that fails a predicate.
//
// Read modes come from FileOptions: buffered (default), direct (O_DIRECT; requests are widened to
// the file's alignment and read into AlignedBuffers) or mmap (chunks are checksummed and, when not
// compressed, handed to the sink straight from the mapping; like any mapping it must not be
// truncated while open, which published store files never are).
// Reads in flight: unless the file is mapped, a reader keeps up to
// BrickReaderOptions::requests_in_flight requests outstanding (its own I/O threads issue them
// into per-request aligned buffers and verify their chunks' checksums; the calling thread
// decompresses and hands records to the sink strictly in file-request order), within one range and, through
// ReadRanges(), across ranges: whole ranges and bounded prefixes are read as requests of up to
// max_request_bytes that run across range boundaries, sharing a chunk two ranges meet in and
// skipping a gap between ranges of at most 1/32 of the request's bytes so far. Unbounded prefix
// continuations are not issued speculatively, so bytes read stay what a
// synchronous read would fetch; in an uncompressed file the I/O thread that read a prefix's request
// checks its records and reads on itself while they all hold (up to kChainBytes), so dependent
// reads do not wait for the calling thread. ReadRangeViews() hands out the records without a copy: views of
// the read buffers (storage/store/read_buffer_pool.h; decompressed chunks, or the mapping).
// Ownership: the reader owns its ReadableFile and its I/O threads (joined by the destructor).
// Records passed to a sink are valid only during the call; a RecordView's records as long as a
// copy of its `owner` lives (views of the mapping: as long as the reader). Thread safety: every const method
// may be called from many threads at once (ReadAt is const, buffers are per call, the I/O threads serve all
// callers, statistics are atomic).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "storage/store/brick_format.h"
#include "storage/store/read_buffer_pool.h"

namespace voxstore {

struct BrickReaderOptions {
  // Largest read request when coalescing adjacent chunks (one chunk larger than this is read alone).
  size_t max_request_bytes = 2 << 20;
  // Read requests kept in flight (by the reader's own I/O threads, started on first use) when the
  // file is not mapped; 1 reads synchronously on the calling thread.
  int requests_in_flight = 16;
  // Free read buffers kept for reuse (see ReadRangeViews).
  size_t pooled_bytes = size_t{64} << 20;
};

// One range of a batched read (BrickFileReader::ReadRanges): records [first, first + count), or,
// when `prefix`, only those at its front for which the predicate holds. A `bounded` prefix is
// known to hold for every record outside the range's last chunk (its length was cut from an index
// summary): it is read at once like a whole range, and a record failing the predicate before its
// last chunk is reported as corruption.
struct RecordRange {
  uint64_t first = 0;
  uint64_t count = 0;
  bool prefix = false;
  bool bounded = false;
};

// I/O of a reader: cumulative over all threads since Open() or ResetStats() (stats()), or of one
// call (ReadRangeViews' call_stats; chunks there are the chunks its requests spanned).
struct BrickReadStats {
  uint64_t bytes_read = 0;  // bytes requested from the file (or touched in the mapping)
  uint64_t requests = 0;    // read requests (mapped spans count as one request each)
  uint64_t chunks = 0;      // chunks checksummed (and decompressed)
};

// `count` consecutive records at `records`, kept valid by `owner` (null for views of a mapping,
// valid while the reader lives), which holds `owner_bytes` of memory (views of one read share it).
struct RecordView {
  const char* records = nullptr;
  size_t count = 0;
  std::shared_ptr<const void> owner;
  size_t owner_bytes = 0;
};

// Chunks [first, end) hold a record range.
struct ChunkSpan {
  uint64_t first = 0;
  uint64_t end = 0;
  uint64_t size() const { return end - first; }
};

class BrickFileReader {
 public:
  // Called with `n` consecutive records (n × record_bytes() bytes at `records`); a non-OK Status
  // stops the read and is returned.
  using RecordSink = std::function<Status(const char* records, size_t n)>;
  using RecordPredicate = std::function<bool(const char* record)>;
  // Called with consecutive records that it may keep (RecordView::owner); a non-OK Status stops
  // the read and is returned.
  using RecordViewSink = std::function<Status(RecordView view)>;

  ~BrickFileReader();

  static Result<std::unique_ptr<BrickFileReader>> Open(FileSystem* fs, const std::string& path,
                                                       const FileOptions& file_options = {},
                                                       const BrickReaderOptions& options = {});

  uint64_t record_count() const { return footer_.record_count; }
  uint32_t record_bytes() const { return footer_.layout.record_bytes; }
  uint32_t records_per_chunk() const { return footer_.layout.records_per_chunk; }
  Compression compression() const { return footer_.layout.compression; }
  const BrickReaderOptions& options() const { return options_; }
  uint64_t file_size() const { return footer_.file_size; }
  const std::vector<ChunkEntry>& chunks() const { return chunks_; }
  const std::string& path() const { return file_->path(); }
  // Asks the OS to drop the file's cached pages (cold-cache measurements; best effort).
  void DropCache() const { file_->DropCache(); }

  // The chunks holding records [first_record, first_record + count); empty when count == 0.
  // REQUIRES: the range lies within [0, record_count()).
  ChunkSpan ChunkRange(uint64_t first_record, uint64_t count) const;

  // Hands records [first, first + count) to `sink` in order, one call per chunk touched.
  Status ReadRecords(uint64_t first, uint64_t count, const RecordSink& sink) const;
  // Hands records first, first + 1, ... to `sink` while `predicate` holds, at most max_count of
  // them, and returns how many it handed over. Reads start with one chunk and double the request
  // (up to max_request_bytes) while the prefix goes on, so at most about half the bytes read lie
  // beyond the prefix.
  Result<uint64_t> ReadRecordsWhile(uint64_t first, uint64_t max_count, const RecordPredicate& predicate,
                                    const RecordSink& sink) const;
  // Reads several ranges, handing their records to `sink` range by range, in order, with up to
  // requests_in_flight requests outstanding across range boundaries (a range's next request after
  // a prefix continues is issued only once the prefix is seen to continue). `predicate` is used
  // for the prefix ranges (may be empty when there are none); it may be called on the reader's I/O
  // threads, several at once. Returns the records handed over.
  // On failure the sink has received the records of the requests before the failing one.
  Result<uint64_t> ReadRanges(std::span<const RecordRange> ranges, const RecordPredicate& predicate,
                              const RecordSink& sink) const;
  // ReadRanges() handing out views of the read buffers instead of records to copy: one view per
  // request (direct, buffered) or chunk (compressed, mapped) touched, holding its buffer until the
  // view's owner is released. Buffers come from a pool of the reader, kept up to
  // BrickReaderOptions::pooled_bytes free. `call_stats` (may be null) receives this call's own
  // requests, bytes and chunks, exact while other calls read the same file at once.
  Result<uint64_t> ReadRangeViews(std::span<const RecordRange> ranges, const RecordPredicate& predicate,
                                  const RecordViewSink& sink, BrickReadStats* call_stats = nullptr) const;
  // Reads every chunk, verifying checksums and decompressed sizes.
  Status VerifyAll() const;

  BrickReadStats stats() const;
  void ResetStats();

 private:
  class IoThreads;
  struct Part;
  struct Request;
  class Pipeline;

  // Bytes of a prefix an I/O thread reads on by itself before handing the request back.
  static constexpr uint64_t kChainBytes = uint64_t{8} << 20;

  BrickFileReader(std::unique_ptr<ReadableFile> file, const BrickReaderOptions& options);
  Status Load();
  Status CheckRange(uint64_t first, uint64_t count) const;
  uint64_t FirstRecordOf(uint64_t chunk) const { return chunk * records_per_chunk(); }
  // A read of chunks from `first` (at most `limit` of them, before `end`, coalesced up to
  // max_request_bytes), with its buffer; counted as a request.
  Part NewPart(uint64_t first, uint64_t end, uint64_t limit) const;
  // A read of exactly chunks [first, end), with its buffer; counted as a request.
  Part MakePart(uint64_t first, uint64_t end) const;
  // Whether one request of chunks from `first` through `last` stays within max_request_bytes.
  bool Fits(uint64_t first, uint64_t last) const {
    return chunks_[last].offset + chunks_[last].stored_bytes - chunks_[first].offset <= options_.max_request_bytes;
  }
  // Whether `predicate` holds for every record of `range` in the (read, raw) part.
  bool AllHold(const RecordRange& range, const Part& part, const RecordPredicate& predicate) const;
  // Runs one request: its reads and their chunks' checksums.
  void Fetch(Request* request) const;
  // The I/O threads, started on first use; null when reads are synchronous.
  IoThreads* io_threads() const;

  std::unique_ptr<ReadableFile> file_;
  BrickReaderOptions options_;
  mutable std::once_flag io_once_;
  mutable std::unique_ptr<IoThreads> io_;
  std::shared_ptr<ReadBufferPool> buffers_;
  BrickFooter footer_;
  std::vector<ChunkEntry> chunks_;
  mutable std::atomic<uint64_t> bytes_read_{0};
  mutable std::atomic<uint64_t> requests_{0};
  mutable std::atomic<uint64_t> chunks_read_{0};
};

}  // namespace voxstore
