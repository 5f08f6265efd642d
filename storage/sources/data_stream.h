// DataStream: random-access reads of the (decoded) data section of one file, shared by every volume
// source. A plain stream forwards each read to ReadableFile::ReadAt; a compressed one (gzip, zlib,
// zstd) decodes forward from `file_offset`, skipping by decoding, and restarts from the beginning of
// the compressed data when asked for an offset behind its position. Only a bounded scratch buffer is
// held, never the whole file.
//
// A DataStream owns its ReadableFile. Not thread-safe: one reader at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore {

enum class Codec { kNone, kGzip, kZlib, kZstd };

// "raw", "gzip", "zlib", "zstd".
std::string_view CodecName(Codec codec);

class DataStream {
 public:
  virtual ~DataStream() = default;
  // Reads exactly n bytes at decoded offset `offset` (relative to the start of the data). Fails with
  // a one-line Corruption naming the file when the data ends first.
  virtual Status ReadAt(uint64_t offset, void* buf, size_t n) = 0;
  // Fails unless the decoded data ends exactly at `offset` (used where a file must hold exactly the
  // volume, so that wrong dimensions are never read silently).
  virtual Status ExpectEndAt(uint64_t offset) = 0;
  virtual const std::string& path() const = 0;
  virtual Codec codec() const = 0;
};

// While one is alive on a thread, a compressed stream closed on that thread is kept (its decoder and
// position), and a later stream of the same file system, path, start and codec on that thread whose
// read lies at or beyond the kept position goes on from it instead of decoding from the start: the
// volumes of a 4-D .nii.gz read in order, as a series ingest reads them, then cost one pass over
// the file, not T²/2 volumes. One stream is kept at a time (a closing stream does not replace a
// further-along one of the same data) and freed when the outermost scope ends. A file rewritten while its
// stream is kept is not noticed: a scope spans one command's reading of its input, no longer.
class KeepDecoderScope {
 public:
  KeepDecoderScope();
  ~KeepDecoderScope();
  KeepDecoderScope(const KeepDecoderScope&) = delete;
  KeepDecoderScope& operator=(const KeepDecoderScope&) = delete;
};

// Opens `path` through `fs`; the data section starts at byte `file_offset` of the file (for a
// compressed codec: where the compressed stream starts).
Result<std::unique_ptr<DataStream>> OpenDataStream(FileSystem* fs, const std::string& path,
                                                   uint64_t file_offset, Codec codec);

}  // namespace voxstore
