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

// One read: the stored bytes of chunks [first, end).
struct BrickFileReader::Part {
  uint64_t first = 0, end = 0;
  uint64_t byte_start = 0, byte_end = 0;  // the file bytes it asks for
  std::shared_ptr<AlignedBuffer> buffer;  // null when the file is mapped
  const char* data = nullptr;             // the bytes of chunk `first` onwards, once read
  uint64_t checked_end = 0;               // chunks [first, checked_end) passed their checksums
};

// One entry of the pipeline's window: a read serving ranges_[first_range, end_range) of a
// ReadRanges call, and for an unbounded prefix (`chain`, one range) of an uncompressed file the
// continuations its I/O thread chained on while every record held the predicate (up to
// kChainBytes; each a read of twice the chunks of the one before).
struct BrickFileReader::Request {
  const RecordRange* range = nullptr;  // ranges_[first_range]
  size_t first_range = 0, end_range = 0;
  bool chain = false;
  uint64_t range_end = 0;  // chain: the range's chunk end
  const RecordPredicate* predicate = nullptr;
  std::vector<Part> parts;
  uint64_t grow = 1;  // chunks of the last part when it continues a prefix
  Status status;
  uint64_t requested = 0;
  uint64_t chained_bytes = 0;
  bool done = false;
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
      Wait(r.get());
      reader_.bytes_read_.fetch_add(r->requested, std::memory_order_relaxed);
      counted_.bytes_read += r->requested;
      counted_.requests += r->parts.size();
      for (const Part& p : r->parts) counted_.chunks += p.end - p.first;
      // A failed read is the request's last part: the records of the parts before it go out first.
      const size_t good = r->status.ok() ? r->parts.size() : r->parts.size() - 1;
      bool go_on = true;
      for (size_t i = 0; i < good && go_on; ++i) {
        VOXSTORE_ASSIGN_OR_RETURN(go_on, ConsumePart(*r, r->parts[i]));
      }
      VOXSTORE_RETURN_IF_ERROR(r->status);
      const uint64_t end = r->parts.back().end;
      if (r->chain && go_on && end < r->range_end) {  // the prefix goes on: next request first
        window_.push_front(Issue(NewRequest(r->first_range, r->first_range + 1, r->range_end, true, 2 * r->grow),
                                 reader_.NewPart(end, r->range_end, 2 * r->grow)));
      }
      Refill();
    }
    return taken_;
  }
  // The requests this pipeline has waited for.
  const BrickReadStats& counted() const { return counted_; }

 private:
  void Wait(Request* r) {
    if (io_ != nullptr) io_->Wait(r);
  }
  ChunkSpan SpanOf(size_t range) const { return reader_.ChunkRange(ranges_[range].first, ranges_[range].count); }
  std::unique_ptr<Request> NewRequest(size_t first_range, size_t end_range, uint64_t range_end, bool chain,
                                      uint64_t grow) {
    auto r = std::make_unique<Request>();
    r->range = &ranges_[first_range];
    r->first_range = first_range;
    r->end_range = end_range;
    r->chain = chain;
    r->range_end = range_end;
    r->predicate = &predicate_;
    r->grow = grow;
    return r;
  }
  // Starts the request's read `part` at once.
  std::unique_ptr<Request> Issue(std::unique_ptr<Request> r, Part part) {
    r->parts.push_back(std::move(part));
    if (io_ == nullptr) {
      reader_.Fetch(r.get());
      r->done = true;
    } else {
      io_->Submit(r.get());
    }
    return r;
  }
  // Issues the next requests in file order while the window has room: the first (one-chunk)
  // request of an unbounded prefix, or a read of whole ranges and bounded prefixes.
  void Refill() {
    const size_t depth = io_ == nullptr ? 1 : static_cast<size_t>(reader_.options_.requests_in_flight);
    while (window_.size() < depth && next_range_ < ranges_.size()) {
      const RecordRange& range = ranges_[next_range_];
      const ChunkSpan span = SpanOf(next_range_);
      if (span.size() == 0) {
        ++next_range_;
        continue;
      }
      if (range.prefix && !range.bounded) {
        window_.push_back(Issue(NewRequest(next_range_, next_range_ + 1, span.end, true, 1),
                                reader_.NewPart(span.first, span.end, 1)));
        ++next_range_;
        continue;
      }
      window_.push_back(NextSpanRequest());
    }
  }
  // The read from chunk next_chunk_ of ranges_[next_range_] (a whole range or bounded prefix) on:
  // up to max_request_bytes, running on into the following such ranges while their chunks continue
  // it, sharing a chunk or after a gap of at most 1/32 of the bytes so far.
  std::unique_ptr<Request> NextSpanRequest() {
    const std::vector<ChunkEntry>& chunks = reader_.chunks_;
    const size_t a = next_range_;
    const uint64_t first = std::max(SpanOf(a).first, next_chunk_);
    uint64_t end = first;  // chunks [first, end) taken so far
    size_t b = a;
    for (; b < ranges_.size(); ++b) {
      const ChunkSpan s = SpanOf(b);
      if (s.size() == 0) continue;
      if (b > a) {
        if (ranges_[b].prefix && !ranges_[b].bounded) break;
        if (s.first >= end) {
          const uint64_t taken_end = chunks[end - 1].offset + chunks[end - 1].stored_bytes;
          const uint64_t gap = chunks[s.first].offset - taken_end;
          if (gap * 32 > taken_end - chunks[first].offset || !reader_.Fits(first, s.first)) break;
        }
      }
      uint64_t e = std::max(end, s.first);
      while (e < s.end && (e == first || reader_.Fits(first, e))) ++e;
      end = e;
      if (end < s.end) {  // range b goes on in the next request
        next_range_ = b;
        next_chunk_ = end;
        return Issue(NewRequest(a, b + 1, 0, false, 1), reader_.MakePart(first, end));
      }
    }
    next_range_ = b;
    next_chunk_ = 0;
    return Issue(NewRequest(a, b, 0, false, 1), reader_.MakePart(first, end));
  }
  // Checks (and decompresses) the part's chunks and hands views of the records of the request's
  // ranges in them to the sink, one per range and chunk; false when a chained prefix ended in it.
  Result<bool> ConsumePart(const Request& r, const Part& p) {
    const uint64_t per_chunk = reader_.records_per_chunk();
    const size_t rb = reader_.record_bytes();
    size_t from = r.first_range;  // the request's ranges before it end before the current chunk
    for (uint64_t k = p.first; k < p.end; ++k) {
      const uint64_t base = k * per_chunk;
      while (from < r.end_range && ranges_[from].first + ranges_[from].count <= base) ++from;
      if (from == r.end_range || ranges_[from].first >= base + per_chunk) continue;  // a gap chunk
      const ChunkEntry& chunk = reader_.chunks_[k];
      reader_.chunks_read_.fetch_add(1, std::memory_order_relaxed);
      if (k >= p.checked_end) {
        return Status::Corruption(reader_.path() + ": chunk " + std::to_string(p.checked_end) +
                                  " checksum mismatch");
      }
      const char* raw = p.data + (chunk.offset - p.byte_start);
      std::shared_ptr<const void> owner = p.buffer;
      size_t owner_bytes = p.buffer != nullptr ? p.buffer->size() : 0;
      if (dctx_ != nullptr) {
        std::shared_ptr<AlignedBuffer> decompressed = reader_.buffers_->Take(chunk.raw_bytes);
        const size_t n = ZSTD_decompressDCtx(dctx_.get(), decompressed->data(), chunk.raw_bytes, raw,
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
      for (size_t i = from; i < r.end_range && ranges_[i].first < base + per_chunk; ++i) {
        const RecordRange& range = ranges_[i];
        const uint64_t lo = std::max(range.first, base);
        const uint64_t hi = std::min(range.first + range.count, base + per_chunk);
        uint64_t j = hi;
        if (range.prefix) {
          for (j = lo; j < hi && predicate_(raw + (j - base) * rb);) ++j;
        }
        if (j > lo) VOXSTORE_RETURN_IF_ERROR(sink_(RecordView{raw + (lo - base) * rb, j - lo, owner, owner_bytes}));
        taken_ += j - lo;
        if (j == hi) continue;
        if (r.chain) return false;
        if (k + 1 < SpanOf(i).end) {
          return Status::Corruption(reader_.path() + ": record " + std::to_string(j) + " ends the prefix of records [" +
                                    std::to_string(range.first) + ", " + std::to_string(range.first + range.count) +
                                    ") before its last chunk (the index's chunk summary disagrees with the file)");
        }
      }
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
  BrickReadStats counted_;
  std::unique_ptr<ZSTD_DCtx, DCtxFree> dctx_;
};

BrickFileReader::Part BrickFileReader::NewPart(uint64_t first, uint64_t end, uint64_t limit) const {
  uint64_t e = first + 1;
  while (e < end && e - first < limit && Fits(first, e)) ++e;
  return MakePart(first, e);
}

BrickFileReader::Part BrickFileReader::MakePart(uint64_t first, uint64_t end) const {
  Part p;
  p.first = first;
  p.end = end;
  p.byte_start = chunks_[first].offset;
  p.byte_end = chunks_[end - 1].offset + chunks_[end - 1].stored_bytes;
  if (file_->MappedData() == nullptr) {
    const uint64_t a = file_->alignment();
    p.buffer = buffers_->Take(AlignUp(p.byte_end, a) - AlignDown(p.byte_start, a));
  }
  requests_.fetch_add(1, std::memory_order_relaxed);
  return p;
}

bool BrickFileReader::AllHold(const RecordRange& range, const Part& p,
                              const RecordPredicate& predicate) const {
  const uint64_t per_chunk = records_per_chunk();
  const size_t rb = record_bytes();
  for (uint64_t k = p.first; k < p.end; ++k) {
    const char* raw = p.data + (chunks_[k].offset - p.byte_start);
    const uint64_t base = k * per_chunk;
    const uint64_t lo = std::max(range.first, base),
                   hi = std::min(range.first + range.count, base + per_chunk);
    for (uint64_t j = lo; j < hi; ++j) {
      if (!predicate(raw + (j - base) * rb)) return false;
    }
  }
  return true;
}

// Reads the request's bytes and checks its chunks' checksums up to the first mismatch (on the I/O
// thread, so that checking runs in parallel with the caller's decoding); then, for a prefix of raw
// records that holds throughout, reads on (no hand-off to the caller between dependent reads).
void BrickFileReader::Fetch(Request* r) const {
  for (;;) {
    Part& p = r->parts.back();
    Result<const char*> got = ReadSpan(*file_, p.byte_start, p.byte_end, p.buffer.get(), &r->requested);
    r->status = got.status();
    if (!got.ok()) return;
    p.data = *got;
    p.checked_end = p.first;
    while (p.checked_end < p.end) {
      const ChunkEntry& chunk = chunks_[p.checked_end];
      if (Checksum64(p.data + (chunk.offset - p.byte_start), chunk.stored_bytes) != chunk.checksum) break;
      ++p.checked_end;
    }
    r->chained_bytes += p.byte_end - p.byte_start;
    const bool chain = r->chain && compression() == Compression::kNone && p.checked_end == p.end &&
                       p.end < r->range_end && r->chained_bytes < kChainBytes;
    if (!chain || !AllHold(*r->range, p, *r->predicate)) return;
    r->grow *= 2;
    r->parts.push_back(NewPart(p.end, r->range_end, r->grow));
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
                                                 const RecordPredicate& predicate, const RecordViewSink& sink,
                                                 BrickReadStats* call_stats) const {
  for (const RecordRange& r : ranges) VOXSTORE_RETURN_IF_ERROR(CheckRange(r.first, r.count));
  Pipeline pipeline(*this, ranges, predicate, sink);
  Result<uint64_t> records = pipeline.Run();
  if (call_stats != nullptr) *call_stats = pipeline.counted();
  return records;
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
