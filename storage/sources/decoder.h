// Decoder: the codec-specific half of a compressed DataStream (data_stream.h). Decodes a compressed
// stream that starts at a byte offset of a ReadableFile, forward only, and can start over.
//
// Internal to storage/sources. A Decoder borrows its file (the DataStream owns both). Not
// thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "storage/sources/data_stream.h"

namespace voxstore {

class Decoder {
 public:
  virtual ~Decoder() = default;
  // Decodes the next bytes into buf; returns n, or fewer only when the decoded data ends.
  virtual Result<size_t> Read(void* buf, size_t n) = 0;
  // Starts again from the first byte of the compressed stream.
  virtual Status Restart() = 0;
};

// libzstd streaming decoder (ZSTD_decompressStream); frames may follow each other.
std::unique_ptr<Decoder> NewZstdDecoder(const ReadableFile* file, uint64_t offset);
// Boost.iostreams gzip_decompressor (codec kGzip) or zlib_decompressor (codec kZlib).
std::unique_ptr<Decoder> NewInflateDecoder(const ReadableFile* file, uint64_t offset, Codec codec);

}  // namespace voxstore
