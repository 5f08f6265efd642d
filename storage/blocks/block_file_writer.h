// BlockFileWriter: cuts a volume into blocks (BlockGrid) and writes them as one block file
// (docs/block_format.md), reading the VolumeSource slab by slab (b + 1 slices in memory at a time,
// every slice read once, in increasing z).
//
// Each block is stored with its (min, max) and a checksum; constant blocks get a table entry but
// no payload. The file is published atomically: written to "<path>.tmp", synced, renamed over
// `path`, and the directory synced, so a crash leaves either the old file or the new one.
// Thread safety: Write() is a pure function of its arguments; the source is used by one thread.
#pragma once

#include <cstdint>
#include <string>

#include "voxstore/progress.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore {

struct BlockFileSummary {
  int64_t blocks = 0;           // all blocks of the grid
  int64_t constant_blocks = 0;  // stored without payload
  uint64_t file_bytes = 0;
};

class BlockFileWriter {
 public:
  // Writes the block file of `source` with block size `b` (4 or 8) to `path`. Progress counts
  // slices read. Errors name the source or the file.
  static Result<BlockFileSummary> Write(FileSystem* fs, const std::string& path, VolumeSource* source, int b,
                                        Progress* progress = NoProgress());
};

}  // namespace voxstore
