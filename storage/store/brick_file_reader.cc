#include "storage/store/brick_file_reader.h"

#include <zstd.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <limits>
#include <thread>

#include "storage/base/aligned_buffer.h"
#include "storage/base/checksum.h"

namespace voxstore {
namespace {

struct DCtxFree {
  void operator()(ZSTD_DCtx* ctx) const { ZSTD_freeDCtx(ctx); }
};

// Bytes [start, end) of `file`: a pointer into its mapping, or read into `buf` (widened to the
// file's alignment, reallocated when too small). Adds the bytes requested to *requested.
Result<const char*> ReadSpan(const ReadableFile& file, uint64_t start, uint64_t end, AlignedBuffer* buf,
                             uint64_t* requested) {
  if (const char* map = file.MappedData(); map != nullptr) {
    *requested += end - start;
    return map + start;
  }
  const uint64_t a = file.alignment();
  const uint64_t aligned_start = AlignDown(start, a);
  const uint64_t length = AlignUp(end, a) - aligned_start;
  if (buf->size() < length) *buf = AlignedBuffer(length);
  *requested += length;
  VOXSTORE_ASSIGN_OR_RETURN(size_t got, file.ReadAt(aligned_start, buf->data(), length));
  if (got < end - aligned_start) {
    return Status::IOError(file.path() + ": short read at offset " + std::to_string(aligned_start) +
                           " (got " + std::to_string(got) + " of " + std::to_string(end - aligned_start) +
                           " bytes)");
  }
  return static_cast<const char*>(buf->data() + (start - aligned_start));
}

}  // namespace

Result<std::unique_ptr<BrickFileReader>> BrickFileReader::Open(FileSystem* fs, const std::string& path,
                                                               const FileOptions& file_options,
                                                               const BrickReaderOptions& options) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewReadableFile(path, file_options));
  std::unique_ptr<BrickFileReader> reader(new BrickFileReader(std::move(file), options));
  VOXSTORE_RETURN_IF_ERROR(reader->Load());
  return reader;
}

Status BrickFileReader::Load() {
  const std::string& name = file_->path();
  const uint64_t size = file_->Size();
  AlignedBuffer buf;
  uint64_t requested = 0;
  auto corrupt = [&](const std::string& what) { return Status::Corruption(name + ": " + what); };

  // Header first: a file that does not start with the magic is not a brick file at all.
  const uint64_t head = std::min<uint64_t>(size, kBrickHeaderBytes);
  VOXSTORE_ASSIGN_OR_RETURN(const char* header, ReadSpan(*file_, 0, head, &buf, &requested));
  if (head < sizeof kBrickMagic || !HasBrickMagic(header))
    return corrupt("not a voxstore brick file (bad magic)");
  std::string header_bytes(header, head);
  if (size < kBrickHeaderBytes + kBrickFooterBytes) {
    return corrupt("truncated (no footer in its " + std::to_string(size) + " bytes)");
  }
  VOXSTORE_ASSIGN_OR_RETURN(const char* footer_bytes,
                            ReadSpan(*file_, size - kBrickFooterBytes, size, &buf, &requested));
  if (!HasBrickMagic(footer_bytes + kBrickFooterBytes - sizeof kBrickMagic)) {
    return corrupt("truncated (no footer in its " + std::to_string(size) + " bytes)");
  }
  Result<BrickFooter> footer = DecodeBrickFooter(footer_bytes);
  if (!footer.ok()) return footer.status().WithContext(name);
  footer_ = *footer;
  if (footer_.file_size != size) {
    return corrupt((size < footer_.file_size ? "truncated (footer says " : "oversized (footer says ") +
                   std::to_string(footer_.file_size) + " bytes, file has " + std::to_string(size) + ")");
  }
  Result<BrickLayout> layout = DecodeBrickHeader(header_bytes.data());
  if (!layout.ok()) return layout.status().WithContext(name);
  const BrickLayout& f = footer_.layout;
  if (layout->record_bytes != f.record_bytes || layout->records_per_chunk != f.records_per_chunk ||
      layout->compression != f.compression) {
    return corrupt("header disagrees with footer");
  }

  // The footer's numbers must describe exactly the bytes between header and footer.
  const uint64_t chunk_bytes = uint64_t{f.records_per_chunk} * f.record_bytes;
  if (f.record_bytes == 0 || f.records_per_chunk == 0 || chunk_bytes > kMaxChunkBytes) {
    return corrupt("footer inconsistent (records of " + std::to_string(f.record_bytes) + " bytes, " +
                   std::to_string(f.records_per_chunk) + " per chunk)");
  }
  const uint64_t chunk_count =
      footer_.record_count / f.records_per_chunk + (footer_.record_count % f.records_per_chunk != 0 ? 1 : 0);
  if (chunk_count > size / kChunkEntryBytes || footer_.chunk_table_bytes != chunk_count * kChunkEntryBytes ||
      footer_.chunk_table_offset < kBrickHeaderBytes || footer_.chunk_table_offset > size ||
      footer_.chunk_table_offset + footer_.chunk_table_bytes + kBrickFooterBytes != size) {
    return corrupt("footer inconsistent (" + std::to_string(footer_.record_count) +
                   " records, chunk table of " + std::to_string(footer_.chunk_table_bytes) +
                   " bytes at offset " + std::to_string(footer_.chunk_table_offset) + ")");
  }

  const uint64_t table_end = footer_.chunk_table_offset + footer_.chunk_table_bytes;
  VOXSTORE_ASSIGN_OR_RETURN(const char* table,
                            ReadSpan(*file_, footer_.chunk_table_offset, table_end, &buf, &requested));
  if (Checksum64(table, footer_.chunk_table_bytes) != footer_.chunk_table_checksum) {
    return corrupt("chunk table checksum mismatch");
  }
  chunks_.resize(chunk_count);
  const uint64_t alignment = ChunkAlignment(f.compression);
  uint64_t previous_end = kBrickHeaderBytes;
  for (uint64_t i = 0; i < chunk_count; ++i) {
    const ChunkEntry e = DecodeChunkEntry(table + i * kChunkEntryBytes);
    const uint64_t records =
        std::min<uint64_t>(f.records_per_chunk, footer_.record_count - i * f.records_per_chunk);
    const bool raw_ok = e.raw_bytes == records * f.record_bytes &&
                        (f.compression != Compression::kNone || e.stored_bytes == e.raw_bytes);
    if (!raw_ok || e.stored_bytes == 0 || e.offset < previous_end || e.offset % alignment != 0 ||
        e.offset > footer_.chunk_table_offset || e.stored_bytes > footer_.chunk_table_offset - e.offset) {
      return corrupt("chunk " + std::to_string(i) + " entry inconsistent (offset " +
                     std::to_string(e.offset) + ", " + std::to_string(e.stored_bytes) + " stored bytes, " +
                     std::to_string(e.raw_bytes) + " raw bytes)");
    }
    previous_end = e.offset + e.stored_bytes;
    chunks_[i] = e;
  }
  return Status::Ok();
}

ChunkSpan BrickFileReader::ChunkRange(uint64_t first_record, uint64_t count) const {
  if (count == 0) return {};
  return {first_record / records_per_chunk(), (first_record + count - 1) / records_per_chunk() + 1};
}

Status BrickFileReader::CheckRange(uint64_t first, uint64_t count) const {
  if (first > record_count() || count > record_count() - first) {
    return Status::InvalidArgument(path() + ": records [" + std::to_string(first) + ", " +
                                   std::to_string(first + count) + ") outside its " +
                                   std::to_string(record_count()) + " records");
  }
  return Status::Ok();
}

// One read request: the stored bytes of chunks [first, end) of one range of a ReadRanges call.
struct BrickFileReader::Request {
  size_t range = 0;
  uint64_t first = 0, end = 0;
  uint64_t grow = 1;                      // chunks of this request when it continues a prefix
  uint64_t byte_start = 0, byte_end = 0;  // the file bytes it asks for
  std::shared_ptr<AlignedBuffer> buffer;  // null when the file is mapped
  Status status;
  const char* data = nullptr;  // the bytes of chunk `first` onwards, once done
  uint64_t checked_end = 0;    // chunks [first, checked_end) passed their checksums
  uint64_t requested = 0;
  bool done = false;
  bool continued = false;  // prefix: its continuation was decided before it reached the front
};

// Runs read requests on a few threads so that several are in flight; shared by every caller of
// one reader. A request is done when `done` is set under the lock.
class BrickFileReader::IoThreads {
 public:
  IoThreads(const BrickFileReader* reader, int threads) : reader_(reader) {
    for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Serve(); });
  }
  ~IoThreads() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    work_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  void Submit(Request* request) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      queue_.push_back(request);
    }
    work_.notify_one();
  }
  void Wait(Request* request) {
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [&] { return request->done; });
  }
  // Waits until `ready` (evaluated under the lock that guards every request's `done`) holds.
  template <typename Ready>
  void WaitUntil(const Ready& ready) {
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, ready);
  }
  bool IsDone(const Request* request) {
    std::lock_guard<std::mutex> lock(mu_);
    return request->done;
  }

 private:
  void Serve();

  const BrickFileReader* reader_;
  std::mutex mu_;
  std::condition_variable work_, done_;
  std::deque<Request*> queue_;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

void BrickFileReader::IoThreads::Serve() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    work_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;
    Request* r = queue_.front();
    queue_.pop_front();
    lock.unlock();
    reader_->Fetch(r);
    lock.lock();
    r->done = true;
    done_.notify_all();
  }
}

// The requests of one ReadRanges call, issued in file order into a window of at most
// requests_in_flight, consumed from its front.
class BrickFileReader::Pipeline {
 public:
  Pipeline(const BrickFileReader& reader, std::span<const RecordRange> ranges,
           const RecordPredicate& predicate, const RecordViewSink& sink)
      : reader_(reader), ranges_(ranges), predicate_(predicate), sink_(sink), io_(reader.io_threads()) {
    if (reader.compression() == Compression::kZstd) dctx_.reset(ZSTD_createDCtx());
  }
  // Requests still in flight own buffers the I/O threads write into: wait for them.
  ~Pipeline() {
    for (const std::unique_ptr<Request>& r : window_) Wait(r.get());
  }

  Result<uint64_t> Run() {
    Refill();
    while (!window_.empty()) {
      std::unique_ptr<Request> r = std::move(window_.front());
      window_.pop_front();
      WaitFront(r.get());
      reader_.bytes_read_.fetch_add(r->requested, std::memory_order_relaxed);
      VOXSTORE_RETURN_IF_ERROR(r->status);
      VOXSTORE_ASSIGN_OR_RETURN(const bool go_on, Consume(*r));
      const RecordRange& range = ranges_[r->range];
      const uint64_t range_end = reader_.ChunkRange(range.first, range.count).end;
      if (range.prefix && go_on && r->end < range_end &&
          !r->continued) {  // the prefix goes on: next request first
        window_.push_front(NewRequest(r->range, r->end, range_end, 2 * r->grow));
      }
      Refill();
    }
    return taken_;
  }

 private:
  void Wait(Request* r) {
    if (io_ != nullptr) io_->Wait(r);
  }
  // Waits for `front` (just taken from the window); meanwhile, whenever a later prefix request
  // completes, decides at once whether its prefix goes on and issues the continuation, so that
  // dependent prefix reads overlap with the rest of the window.
  void WaitFront(Request* front) {
    if (io_ == nullptr) return;
    for (;;) {
      io_->WaitUntil([&] {
        return front->done || std::any_of(window_.begin(), window_.end(),
                                          [&](const auto& r) { return r->done && Undecided(*r); });
      });
      ContinueFinishedPrefixes();
      if (io_->IsDone(front)) return;
    }
  }
  // A prefix request whose continuation can be decided early: raw records (no decompression).
  bool Undecided(const Request& r) const {
    return ranges_[r.range].prefix && !r.continued && reader_.compression() == Compression::kNone;
  }
  void ContinueFinishedPrefixes() {
    for (size_t i = 0; i < window_.size(); ++i) {
      Request& r = *window_[i];
      if (!Undecided(r) || !io_->IsDone(&r)) continue;
      r.continued = true;
      if (!r.status.ok() || r.checked_end < r.end) continue;  // reported when it reaches the front
      const RecordRange& range = ranges_[r.range];
      const uint64_t range_end = reader_.ChunkRange(range.first, range.count).end;
      if (r.end == range_end || !AllHold(r)) continue;
      window_.insert(window_.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                     NewRequest(r.range, r.end, range_end, 2 * r.grow));
    }
  }
  // Whether the predicate holds for every record of the range in the (uncompressed) request.
  bool AllHold(const Request& r) const {
    const RecordRange& range = ranges_[r.range];
    const uint64_t per_chunk = reader_.records_per_chunk();
    const size_t rb = reader_.record_bytes();
    for (uint64_t k = r.first; k < r.end; ++k) {
      const char* raw = r.data + (reader_.chunks_[k].offset - r.byte_start);
      const uint64_t base = k * per_chunk;
      const uint64_t lo = std::max(range.first, base),
                     hi = std::min(range.first + range.count, base + per_chunk);
      for (uint64_t j = lo; j < hi; ++j) {
        if (!predicate_(raw + (j - base) * rb)) return false;
      }
    }
    return true;
  }
  // A request for chunks from `first` (at most `limit` of them, coalesced up to
  // max_request_bytes), issued at once.
  std::unique_ptr<Request> NewRequest(size_t range, uint64_t first, uint64_t end, uint64_t limit) {
    const std::vector<ChunkEntry>& chunks = reader_.chunks_;
    auto r = std::make_unique<Request>();
    r->range = range;
    r->first = first;
    r->grow = limit;
    const uint64_t start = chunks[first].offset;
    uint64_t e = first + 1;
    while (e < end && e - first < limit &&
           chunks[e].offset + chunks[e].stored_bytes - start <= reader_.options_.max_request_bytes) {
      ++e;
    }
    r->end = e;
    r->byte_start = start;
    r->byte_end = chunks[e - 1].offset + chunks[e - 1].stored_bytes;
    if (reader_.file_->MappedData() == nullptr) {
      const uint64_t a = reader_.file_->alignment();
      r->buffer = reader_.buffers_->Take(AlignUp(r->byte_end, a) - AlignDown(r->byte_start, a));
    }
    reader_.requests_.fetch_add(1, std::memory_order_relaxed);
    if (io_ == nullptr) {
      reader_.Fetch(r.get());
      r->done = true;
    } else {
      io_->Submit(r.get());
    }
    return r;
  }
  // Issues the next requests in file order while the window has room: every request of a whole
  // range, the first (one-chunk) request of a prefix.
  void Refill() {
    const size_t depth = io_ == nullptr ? 1 : static_cast<size_t>(reader_.options_.requests_in_flight);
    while (window_.size() < depth && next_range_ < ranges_.size()) {
      const RecordRange& range = ranges_[next_range_];
      const ChunkSpan span = reader_.ChunkRange(range.first, range.count);
      if (span.size() == 0) {
        ++next_range_;
        continue;
      }
      const uint64_t first = std::max(span.first, next_chunk_);
      auto r =
          NewRequest(next_range_, first, span.end, range.prefix ? 1 : std::numeric_limits<uint64_t>::max());
      if (range.prefix || r->end == span.end) {
        ++next_range_;
        next_chunk_ = 0;
      } else {
        next_chunk_ = r->end;
      }
      window_.push_back(std::move(r));
    }
  }
  // Checks (and decompresses) the request's chunks and hands views of their records of the range
  // to the sink, one per chunk; false when a prefix ended inside it.
  Result<bool> Consume(Request& r) {
    const RecordRange& range = ranges_[r.range];
    const uint64_t range_end = range.first + range.count;
    const uint64_t per_chunk = reader_.records_per_chunk();
    const size_t rb = reader_.record_bytes();
    const uint64_t start = reader_.chunks_[r.first].offset;
    for (uint64_t k = r.first; k < r.end; ++k) {
      const ChunkEntry& chunk = reader_.chunks_[k];
      const char* stored = r.data + (chunk.offset - start);
      reader_.chunks_read_.fetch_add(1, std::memory_order_relaxed);
      if (k == r.checked_end) {
        return Status::Corruption(reader_.path() + ": chunk " + std::to_string(k) + " checksum mismatch");
      }
      const char* raw = stored;
      std::shared_ptr<const void> owner = r.buffer;
      size_t owner_bytes = r.buffer != nullptr ? r.buffer->size() : 0;
      if (dctx_ != nullptr) {
        std::shared_ptr<AlignedBuffer> decompressed = reader_.buffers_->Take(chunk.raw_bytes);
        const size_t n = ZSTD_decompressDCtx(dctx_.get(), decompressed->data(), chunk.raw_bytes, stored,
                                             chunk.stored_bytes);
        if (ZSTD_isError(n) || n != chunk.raw_bytes) {
          return Status::Corruption(reader_.path() + ": chunk " + std::to_string(k) +
                                    " does not decompress to its " + std::to_string(chunk.raw_bytes) +
                                    " bytes");
        }
        raw = decompressed->data();
        owner_bytes = decompressed->size();
        owner = std::move(decompressed);
      }
      const uint64_t base = k * per_chunk;
      const uint64_t lo = std::max(range.first, base);
      const uint64_t hi = std::min(range_end, base + per_chunk);
      uint64_t j = hi;
      if (range.prefix) {
        for (j = lo; j < hi && predicate_(raw + (j - base) * rb);) ++j;
      }
      if (j > lo) {
        VOXSTORE_RETURN_IF_ERROR(
            sink_(RecordView{raw + (lo - base) * rb, j - lo, std::move(owner), owner_bytes}));
      }
      taken_ += j - lo;
      if (j < hi) return false;
    }
    return true;
  }

  const BrickFileReader& reader_;
  std::span<const RecordRange> ranges_;
  const RecordPredicate& predicate_;
  const RecordViewSink& sink_;
  IoThreads* io_;
  std::deque<std::unique_ptr<Request>> window_;
  size_t next_range_ = 0;
  uint64_t next_chunk_ = 0;  // next chunk to request of ranges_[next_range_] (0: its first)
  uint64_t taken_ = 0;
  std::unique_ptr<ZSTD_DCtx, DCtxFree> dctx_;
};

// Reads the request's bytes and checks its chunks' checksums up to the first mismatch (on the I/O
// thread, so that checking runs in parallel with the caller's decoding).
void BrickFileReader::Fetch(Request* r) const {
  Result<const char*> got = ReadSpan(*file_, r->byte_start, r->byte_end, r->buffer.get(), &r->requested);
  r->status = got.status();
  if (!got.ok()) return;
  r->data = *got;
  r->checked_end = r->first;
  while (r->checked_end < r->end) {
    const ChunkEntry& chunk = chunks_[r->checked_end];
    if (Checksum64(r->data + (chunk.offset - r->byte_start), chunk.stored_bytes) != chunk.checksum) break;
    ++r->checked_end;
  }
}

BrickFileReader::BrickFileReader(std::unique_ptr<ReadableFile> file, const BrickReaderOptions& options)
    : file_(std::move(file)), options_(options), buffers_(ReadBufferPool::Create(options.pooled_bytes)) {}

BrickFileReader::~BrickFileReader() = default;

BrickFileReader::IoThreads* BrickFileReader::io_threads() const {
  if (file_->MappedData() != nullptr || options_.requests_in_flight <= 1) return nullptr;
  std::call_once(io_once_, [&] { io_ = std::make_unique<IoThreads>(this, options_.requests_in_flight); });
  return io_.get();
}

Result<uint64_t> BrickFileReader::ReadRangeViews(std::span<const RecordRange> ranges,
                                                 const RecordPredicate& predicate,
                                                 const RecordViewSink& sink) const {
  for (const RecordRange& r : ranges) VOXSTORE_RETURN_IF_ERROR(CheckRange(r.first, r.count));
  Pipeline pipeline(*this, ranges, predicate, sink);
  return pipeline.Run();
}

Result<uint64_t> BrickFileReader::ReadRanges(std::span<const RecordRange> ranges,
                                             const RecordPredicate& predicate, const RecordSink& sink) const {
  return ReadRangeViews(ranges, predicate,
                        [&](const RecordView& view) { return sink(view.records, view.count); });
}

Status BrickFileReader::ReadRecords(uint64_t first, uint64_t count, const RecordSink& sink) const {
  const RecordRange range{first, count, false};
  return ReadRanges({&range, 1}, {}, sink).status();
}

Result<uint64_t> BrickFileReader::ReadRecordsWhile(uint64_t first, uint64_t max_count,
                                                   const RecordPredicate& predicate,
                                                   const RecordSink& sink) const {
  const RecordRange range{first, max_count, true};
  return ReadRanges({&range, 1}, predicate, sink);
}

Status BrickFileReader::VerifyAll() const {
  return ReadRecords(0, record_count(), [](const char*, size_t) { return Status::Ok(); });
}

BrickReadStats BrickFileReader::stats() const {
  BrickReadStats s;
  s.bytes_read = bytes_read_.load(std::memory_order_relaxed);
  s.requests = requests_.load(std::memory_order_relaxed);
  s.chunks = chunks_read_.load(std::memory_order_relaxed);
  return s;
}

void BrickFileReader::ResetStats() {
  bytes_read_.store(0, std::memory_order_relaxed);
  requests_.store(0, std::memory_order_relaxed);
  chunks_read_.store(0, std::memory_order_relaxed);
}

}  // namespace voxstore
