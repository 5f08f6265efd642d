#include "storage/store/brick_file_writer.h"

#include <zstd.h>

#include <algorithm>
#include <cstring>

#include "storage/base/aligned_buffer.h"
#include "storage/base/checksum.h"

namespace voxstore {

// One zstd compression context and its output buffer, reused for every chunk.
class BrickFileWriter::Compressor {
 public:
  Compressor(int level, size_t max_raw_bytes)
      : ctx_(ZSTD_createCCtx()), level_(level), out_(ZSTD_compressBound(max_raw_bytes)) {}
  ~Compressor() { ZSTD_freeCCtx(ctx_); }
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  // Compresses n bytes at `raw`; the frame is at data(), its size returned.
  Result<size_t> Compress(const char* raw, size_t n) {
    const size_t r = ZSTD_compressCCtx(ctx_, out_.data(), out_.size(), raw, n, level_);
    if (ZSTD_isError(r)) return Status::IOError(std::string("zstd compression failed: ") + ZSTD_getErrorName(r));
    return r;
  }
  const char* data() const { return out_.data(); }

 private:
  ZSTD_CCtx* ctx_;
  int level_;
  std::vector<char> out_;
};

Result<std::unique_ptr<BrickFileWriter>> BrickFileWriter::Create(FileSystem* fs, const std::string& path,
                                                                 uint32_t record_bytes,
                                                                 const BrickFileOptions& options) {
  if (record_bytes == 0) return Status::InvalidArgument(path + ": record size must be at least 1 byte");
  BrickLayout layout;
  layout.record_bytes = record_bytes;
  layout.records_per_chunk = options.records_per_chunk != 0
                                 ? options.records_per_chunk
                                 : static_cast<uint32_t>(std::max<size_t>(1, kDefaultChunkBytes / record_bytes));
  layout.compression = options.compression;
  const uint64_t chunk_bytes = uint64_t{layout.records_per_chunk} * record_bytes;
  if (chunk_bytes > kMaxChunkBytes) {
    return Status::InvalidArgument(path + ": chunk of " + std::to_string(layout.records_per_chunk) + " records of " +
                                   std::to_string(record_bytes) + " bytes exceeds " +
                                   std::to_string(kMaxChunkBytes) + " bytes");
  }
  std::unique_ptr<Compressor> compressor;
  if (layout.compression == Compression::kZstd) {
    if (options.zstd_level < ZSTD_minCLevel() || options.zstd_level > ZSTD_maxCLevel()) {
      return Status::InvalidArgument(path + ": zstd level " + std::to_string(options.zstd_level) +
                                     " is outside [" + std::to_string(ZSTD_minCLevel()) + ", " +
                                     std::to_string(ZSTD_maxCLevel()) + "]");
    }
    compressor = std::make_unique<Compressor>(options.zstd_level, chunk_bytes);
  }
  FileOptions file_options;
  file_options.direct_io = true;
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(path, file_options));
  std::unique_ptr<BrickFileWriter> writer(new BrickFileWriter(path, std::move(file), layout, std::move(compressor)));
  char header[kBrickHeaderBytes];
  EncodeBrickHeader(layout, header);
  VOXSTORE_RETURN_IF_ERROR(writer->WriteBytes(header, sizeof header));
  return writer;
}

BrickFileWriter::BrickFileWriter(std::string path, std::unique_ptr<WritableFile> file, BrickLayout layout,
                                 std::unique_ptr<Compressor> compressor)
    : path_(std::move(path)), file_(std::move(file)), layout_(layout), compressor_(std::move(compressor)) {
  pending_.reserve(size_t{layout_.records_per_chunk} * layout_.record_bytes);
}

BrickFileWriter::~BrickFileWriter() = default;

Status BrickFileWriter::Fail(Status status) {
  if (error_.ok()) error_ = status;
  return status;
}

Status BrickFileWriter::WriteBytes(const void* data, size_t n) {
  Status s = file_->Append(data, n);
  if (!s.ok()) return Fail(s);
  position_ += n;
  return Status::Ok();
}

Status BrickFileWriter::WriteChunk(const char* raw, uint32_t n_records) {
  const size_t raw_bytes = size_t{n_records} * layout_.record_bytes;
  const uint64_t start = AlignUp(position_, ChunkAlignment(layout_.compression));
  if (start > position_) {
    static constexpr char kZeros[kDirectIoAlignment] = {};
    VOXSTORE_RETURN_IF_ERROR(WriteBytes(kZeros, start - position_));
  }
  const char* stored = raw;
  size_t stored_bytes = raw_bytes;
  if (compressor_ != nullptr) {
    Result<size_t> r = compressor_->Compress(raw, raw_bytes);
    if (!r.ok()) return Fail(r.status().WithContext(path_));
    stored = compressor_->data();
    stored_bytes = *r;
  }
  ChunkEntry entry;
  entry.offset = start;
  entry.stored_bytes = static_cast<uint32_t>(stored_bytes);
  entry.raw_bytes = static_cast<uint32_t>(raw_bytes);
  entry.checksum = Checksum64(stored, stored_bytes);
  VOXSTORE_RETURN_IF_ERROR(WriteBytes(stored, stored_bytes));
  chunks_.push_back(entry);
  stored_bytes_ += stored_bytes;
  return Status::Ok();
}

Status BrickFileWriter::Append(const void* records, uint64_t count) {
  if (!error_.ok()) return error_;
  if (finished_) return Fail(Status::InvalidArgument(path_ + ": append after Finish"));
  const char* p = static_cast<const char*>(records);
  const size_t rb = layout_.record_bytes;
  const uint64_t per_chunk = layout_.records_per_chunk;
  record_count_ += count;
  while (count > 0) {
    const uint64_t pending_records = pending_.size() / rb;
    if (pending_records == 0 && count >= per_chunk) {  // a whole chunk straight from the caller
      VOXSTORE_RETURN_IF_ERROR(WriteChunk(p, layout_.records_per_chunk));
      p += per_chunk * rb;
      count -= per_chunk;
      continue;
    }
    const uint64_t take = std::min(count, per_chunk - pending_records);
    pending_.insert(pending_.end(), p, p + take * rb);
    p += take * rb;
    count -= take;
    if (pending_records + take == per_chunk) {
      VOXSTORE_RETURN_IF_ERROR(WriteChunk(pending_.data(), layout_.records_per_chunk));
      pending_.clear();
    }
  }
  return Status::Ok();
}

Result<BrickFileSummary> BrickFileWriter::Finish() {
  if (!error_.ok()) return error_;
  if (finished_) return Fail(Status::InvalidArgument(path_ + ": Finish called twice"));
  finished_ = true;
  if (!pending_.empty()) {
    VOXSTORE_RETURN_IF_ERROR(WriteChunk(pending_.data(), static_cast<uint32_t>(pending_.size() / layout_.record_bytes)));
    pending_.clear();
  }
  std::vector<char> table(chunks_.size() * kChunkEntryBytes);
  for (size_t i = 0; i < chunks_.size(); ++i) EncodeChunkEntry(chunks_[i], table.data() + i * kChunkEntryBytes);
  BrickFooter footer;
  footer.layout = layout_;
  footer.record_count = record_count_;
  footer.chunk_table_offset = position_;
  footer.chunk_table_bytes = table.size();
  footer.chunk_table_checksum = Checksum64(table.data(), table.size());
  footer.file_size = position_ + table.size() + kBrickFooterBytes;
  char encoded[kBrickFooterBytes];
  EncodeBrickFooter(footer, encoded);
  VOXSTORE_RETURN_IF_ERROR(WriteBytes(table.data(), table.size()));
  VOXSTORE_RETURN_IF_ERROR(WriteBytes(encoded, sizeof encoded));
  Status s = file_->Sync();
  if (s.ok()) s = file_->Close();
  if (!s.ok()) return Fail(s);
  BrickFileSummary summary;
  summary.records = record_count_;
  summary.chunks = chunks_.size();
  summary.raw_bytes = record_count_ * layout_.record_bytes;
  summary.stored_bytes = stored_bytes_;
  summary.file_bytes = position_;
  return summary;
}

}  // namespace voxstore
