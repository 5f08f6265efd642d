// BrickFileWriter: writes a brick file (storage/store/brick_format.h, docs/store_format.md) — the
// fixed-size records of one time step, appended in the store's global order (bricks of the
// compact interval tree, §4.2.2), cut into checksummed chunks, optionally zstd-compressed.
//
// Usage: Create(), Append() records any number of times, Finish(). The file is written through the
// FileSystem with FileOptions{direct_io = true}: long sequential appends that the POSIX file turns
// into aligned direct writes. Finish() writes the last chunk, the chunk table and the footer, then
// syncs and closes the file. A writer destroyed without Finish() leaves an incomplete file that
// every reader rejects (no footer). After a failed call every later call returns the same error.
// Ownership: the FileSystem is not owned and must outlive the writer.
// Thread safety: one thread at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "storage/store/brick_format.h"

namespace voxstore {

struct BrickFileOptions {
  // Records per chunk; 0 picks max(1, kDefaultChunkBytes / record_bytes), i.e. chunks of ~64 KiB.
  uint32_t records_per_chunk = 0;
  Compression compression = Compression::kNone;
  // zstd level (ZSTD_minCLevel() .. ZSTD_maxCLevel()); used only with Compression::kZstd.
  int zstd_level = 3;
};

// What Finish() wrote.
struct BrickFileSummary {
  uint64_t records = 0;
  uint64_t chunks = 0;
  uint64_t raw_bytes = 0;     // records × record_bytes
  uint64_t stored_bytes = 0;  // sum of the chunks' stored bytes (without padding)
  uint64_t file_bytes = 0;    // the whole file: header, chunks, padding, chunk table, footer
};

class BrickFileWriter {
 public:
  // Creates (or truncates) `path`. Fails on record_bytes == 0, a chunk larger than
  // kMaxChunkBytes, or a zstd level out of range.
  static Result<std::unique_ptr<BrickFileWriter>> Create(FileSystem* fs, const std::string& path,
                                                         uint32_t record_bytes,
                                                         const BrickFileOptions& options = {});
  ~BrickFileWriter();
  BrickFileWriter(const BrickFileWriter&) = delete;
  BrickFileWriter& operator=(const BrickFileWriter&) = delete;

  // Appends `count` records of record_bytes() each, stored contiguously at `records`.
  Status Append(const void* records, uint64_t count);
  // Completes, syncs and closes the file. REQUIRES: called once.
  Result<BrickFileSummary> Finish();

  uint32_t record_bytes() const { return layout_.record_bytes; }
  uint32_t records_per_chunk() const { return layout_.records_per_chunk; }
  uint64_t record_count() const { return record_count_; }
  const std::string& path() const { return path_; }

 private:
  class Compressor;
  BrickFileWriter(std::string path, std::unique_ptr<WritableFile> file, BrickLayout layout,
                  std::unique_ptr<Compressor> compressor);
  // Writes `n_records` raw records at `raw` as one chunk.
  Status WriteChunk(const char* raw, uint32_t n_records);
  Status WriteBytes(const void* data, size_t n);
  Status Fail(Status status);

  std::string path_;
  std::unique_ptr<WritableFile> file_;
  BrickLayout layout_;
  std::unique_ptr<Compressor> compressor_;  // null without compression
  std::vector<char> pending_;               // records of the chunk being filled
  std::vector<ChunkEntry> chunks_;
  uint64_t record_count_ = 0;
  uint64_t position_ = 0;  // bytes written so far
  uint64_t stored_bytes_ = 0;
  Status error_;
  bool finished_ = false;
};

}  // namespace voxstore
