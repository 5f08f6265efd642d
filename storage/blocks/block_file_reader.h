// BlockFileReader: random access to the blocks of one block file (docs/block_format.md).
//
// Open() reads and verifies the header, footer and block table (checksums, offsets inside the
// file); ReadBlock() reads one block's payload and verifies its checksum. Every corruption is a
// one-line Status naming the file and, for a block, its ID and grid position, e.g.
//   "vol/blocks8.vxb: block 17 (1,2,0) checksum mismatch".
// The reader owns its file. Thread safety: all methods are const and safe to call concurrently.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "storage/blocks/block_format.h"
#include "storage/blocks/block_grid.h"
#include "voxstore/file_system.h"

namespace voxstore {

class BlockFileReader {
 public:
  static Result<std::unique_ptr<BlockFileReader>> Open(FileSystem* fs, const std::string& path);

  const std::string& path() const { return file_->path(); }
  const BlockGrid& grid() const { return grid_; }
  ScalarType type() const { return type_; }
  const BlockTableEntry& entry(uint32_t id) const { return table_[id]; }
  // Bytes of one stored payload: grid().ValueCount() samples of type().
  size_t PayloadBytes() const { return grid_.ValueCount() * ScalarSize(type_); }

  // Reads block `id`'s (b+1)^3 samples, native-endian values of type(), x fastest, into `out`
  // (PayloadBytes() bytes). A constant block is filled with its value without touching the file.
  Status ReadBlock(uint32_t id, void* out) const;
  // As ReadBlock, converted to float (exact for every ScalarType); `out` holds ValueCount() floats.
  Status ReadBlockAsFloat(uint32_t id, float* out) const;

  // "block 17 (1,2,0)", for messages.
  std::string DescribeBlock(uint32_t id) const;

 private:
  BlockFileReader(std::unique_ptr<ReadableFile> file, BlockGrid grid, ScalarType type,
                  std::vector<BlockTableEntry> table)
      : file_(std::move(file)), grid_(grid), type_(type), table_(std::move(table)) {}

  std::unique_ptr<ReadableFile> file_;
  BlockGrid grid_;
  ScalarType type_;
  std::vector<BlockTableEntry> table_;
};

}  // namespace voxstore
