#include "storage/store/brick_file_reader.h"

#include <zstd.h>

#include <algorithm>
#include <limits>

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
    return Status::IOError(file.path() + ": short read at offset " + std::to_string(aligned_start) + " (got " +
                           std::to_string(got) + " of " + std::to_string(end - aligned_start) + " bytes)");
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
  if (head < sizeof kBrickMagic || !HasBrickMagic(header)) return corrupt("not a voxstore brick file (bad magic)");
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
  const uint64_t chunk_count = footer_.record_count / f.records_per_chunk +
                               (footer_.record_count % f.records_per_chunk != 0 ? 1 : 0);
  if (chunk_count > size / kChunkEntryBytes || footer_.chunk_table_bytes != chunk_count * kChunkEntryBytes ||
      footer_.chunk_table_offset < kBrickHeaderBytes || footer_.chunk_table_offset > size ||
      footer_.chunk_table_offset + footer_.chunk_table_bytes + kBrickFooterBytes != size) {
    return corrupt("footer inconsistent (" + std::to_string(footer_.record_count) + " records, chunk table of " +
                   std::to_string(footer_.chunk_table_bytes) + " bytes at offset " +
                   std::to_string(footer_.chunk_table_offset) + ")");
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
    const uint64_t records = std::min<uint64_t>(f.records_per_chunk, footer_.record_count - i * f.records_per_chunk);
    const bool raw_ok = e.raw_bytes == records * f.record_bytes &&
                        (f.compression != Compression::kNone || e.stored_bytes == e.raw_bytes);
    if (!raw_ok || e.stored_bytes == 0 || e.offset < previous_end || e.offset % alignment != 0 ||
        e.offset > footer_.chunk_table_offset || e.stored_bytes > footer_.chunk_table_offset - e.offset) {
      return corrupt("chunk " + std::to_string(i) + " entry inconsistent (offset " + std::to_string(e.offset) + ", " +
                     std::to_string(e.stored_bytes) + " stored bytes, " + std::to_string(e.raw_bytes) +
                     " raw bytes)");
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
    return Status::InvalidArgument(path() + ": records [" + std::to_string(first) + ", " + std::to_string(first + count) +
                                   ") outside its " + std::to_string(record_count()) + " records");
  }
  return Status::Ok();
}

Status BrickFileReader::ForEachChunk(ChunkSpan span, Plan plan, const ChunkFn& fn) const {
  AlignedBuffer io;
  std::vector<char> raw_buffer;
  std::unique_ptr<ZSTD_DCtx, DCtxFree> dctx;
  if (compression() == Compression::kZstd) {
    raw_buffer.resize(size_t{records_per_chunk()} * record_bytes());
    dctx.reset(ZSTD_createDCtx());
  }
  uint64_t grow = 1;  // chunks in the next request under Plan::kGrow
  for (uint64_t c = span.first; c < span.end;) {
    const uint64_t limit = plan == Plan::kGrow ? grow : std::numeric_limits<uint64_t>::max();
    const uint64_t start = chunks_[c].offset;
    uint64_t e = c + 1;
    while (e < span.end && e - c < limit &&
           chunks_[e].offset + chunks_[e].stored_bytes - start <= options_.max_request_bytes) {
      ++e;
    }
    uint64_t requested = 0;
    Result<const char*> data =
        ReadSpan(*file_, start, chunks_[e - 1].offset + chunks_[e - 1].stored_bytes, &io, &requested);
    bytes_read_.fetch_add(requested, std::memory_order_relaxed);
    requests_.fetch_add(1, std::memory_order_relaxed);
    if (!data.ok()) return data.status();
    for (uint64_t k = c; k < e; ++k) {
      const ChunkEntry& chunk = chunks_[k];
      const char* stored = *data + (chunk.offset - start);
      chunks_read_.fetch_add(1, std::memory_order_relaxed);
      if (Checksum64(stored, chunk.stored_bytes) != chunk.checksum) {
        return Status::Corruption(path() + ": chunk " + std::to_string(k) + " checksum mismatch");
      }
      const char* raw = stored;
      if (dctx != nullptr) {
        const size_t n = ZSTD_decompressDCtx(dctx.get(), raw_buffer.data(), chunk.raw_bytes, stored, chunk.stored_bytes);
        if (ZSTD_isError(n) || n != chunk.raw_bytes) {
          return Status::Corruption(path() + ": chunk " + std::to_string(k) + " does not decompress to its " +
                                    std::to_string(chunk.raw_bytes) + " bytes");
        }
        raw = raw_buffer.data();
      }
      VOXSTORE_ASSIGN_OR_RETURN(bool go_on, fn(k, raw));
      if (!go_on) return Status::Ok();
    }
    c = e;
    grow *= 2;
  }
  return Status::Ok();
}

Status BrickFileReader::ReadRecords(uint64_t first, uint64_t count, const RecordSink& sink) const {
  VOXSTORE_RETURN_IF_ERROR(CheckRange(first, count));
  const uint64_t end = first + count;
  const size_t rb = record_bytes();
  return ForEachChunk(ChunkRange(first, count), Plan::kCoalesce, [&](uint64_t k, const char* raw) -> Result<bool> {
    const uint64_t base = FirstRecordOf(k);
    const uint64_t lo = std::max(first, base);
    const uint64_t hi = std::min(end, base + records_per_chunk());
    VOXSTORE_RETURN_IF_ERROR(sink(raw + (lo - base) * rb, hi - lo));
    return true;
  });
}

Result<uint64_t> BrickFileReader::ReadRecordsWhile(uint64_t first, uint64_t max_count,
                                                   const RecordPredicate& predicate, const RecordSink& sink) const {
  VOXSTORE_RETURN_IF_ERROR(CheckRange(first, max_count));
  const uint64_t end = first + max_count;
  const size_t rb = record_bytes();
  uint64_t taken = 0;
  const Status status =
      ForEachChunk(ChunkRange(first, max_count), Plan::kGrow, [&](uint64_t k, const char* raw) -> Result<bool> {
        const uint64_t base = FirstRecordOf(k);
        const uint64_t lo = std::max(first, base);
        const uint64_t hi = std::min(end, base + records_per_chunk());
        uint64_t j = lo;
        while (j < hi && predicate(raw + (j - base) * rb)) ++j;
        if (j > lo) VOXSTORE_RETURN_IF_ERROR(sink(raw + (lo - base) * rb, j - lo));
        taken += j - lo;
        return j == hi;
      });
  if (!status.ok()) return status;
  return taken;
}

Status BrickFileReader::VerifyAll() const {
  return ForEachChunk({0, chunks_.size()}, Plan::kCoalesce, [](uint64_t, const char*) -> Result<bool> { return true; });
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
