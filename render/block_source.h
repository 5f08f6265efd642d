// BlockSource: where the renderer's blocks come from — the one seam between the renderer and the
// storage layout. The block cache pages blocks in through it.
//
// The implementation here serves the block files of a directory (one file per block size, named
// by BlockFileName()); a store integration only has to hand over the time step's directory.
// Thread safety: every method is const and safe to call concurrently.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "index/spatial/value_range.h"
#include "voxstore/progress.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "storage/blocks/block_file_reader.h"
#include "storage/blocks/block_format.h"
#include "storage/blocks/block_grid.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore::render {

class BlockSource {
 public:
  virtual ~BlockSource() = default;
  virtual const BlockGrid& grid() const = 0;
  virtual ScalarType type() const = 0;
  // (min, max) over block `id`'s vertices.
  virtual index::ValueRange range(uint32_t id) const = 0;
  // Reads block `id`'s grid().ValueCount() samples as float into `out`; errors name file and block.
  virtual Status ReadBlock(uint32_t id, float* out) const = 0;
  // Receives one block's samples (valid during the call only).
  using BlockSink = std::function<Status(uint32_t id, const float* values)>;
  // Reads the blocks `ids` and hands each to `sink` once, in any order: a source backed by one
  // file reads them in file order with few long requests. A non-OK Status stops the read.
  virtual Status ReadBlocks(std::span<const uint32_t> ids, const BlockSink& sink) const;
  // Bytes read from storage per block read (for statistics).
  virtual size_t StoredBlockBytes() const = 0;
  // Bytes this source has read from its files so far, whole chunks included, where it counts them
  // (cold-frame statistics: read ÷ needed); nullopt otherwise.
  virtual std::optional<uint64_t> BytesReadFromFiles() const { return std::nullopt; }
  // Every block's gradient-magnitude range (render/gradient.h) by id, where the store recorded them
  // at ingest (exact: the ranges a pass over the gradient blocks finds); nullopt otherwise.
  virtual std::optional<std::vector<index::ValueRange>> RecordedGradientRanges() const { return std::nullopt; }
};

// A BlockSource over one block file.
std::unique_ptr<BlockSource> NewBlockFileSource(std::unique_ptr<BlockFileReader> reader);

// Opens `dir`/BlockFileName(b) (storage/blocks/block_format.h).
Result<std::unique_ptr<BlockSource>> OpenBlockDirectory(FileSystem* fs, const std::string& dir, int b);
// Writes one block file per size in `sizes` into `dir` (created if missing), reading `source`
// once per size, and the spatial index file beside each (index/spatial/spatial_index_file.h).
Status BuildBlockDirectory(FileSystem* fs, const std::string& dir, VolumeSource* source, std::span<const int> sizes,
                           Progress* progress = NoProgress());

}  // namespace voxstore::render
