// SpatialIndexFile: the renderer's spatial indexes of one block file, stored beside it at ingest
// (dissertation §5.2.1, Table 5.3): the BONO tree over the block grid and every block's min/max
// octree, so that opening a store for rendering builds neither.
//
// File "spatial4.vxs" / "spatial8.vxs" (SpatialIndexFileName), little-endian. Stored on disk:
// never change a field without bumping the version.
//   header (64 B): magic "VXSPATL1", version (u32), b (u32), sample type (u32), zero (u32),
//                  block count (u64), BONO bytes (u64), octrees per chunk (u64), stored octrees (u64),
//                  Checksum64 of the 56 bytes before it (u64)
//   BONO tree: BonoTree::Serialize() (its own magic and checksum)
//   octree chunks: the octrees of the non-constant blocks (vmin < vmax), in ID order, octrees per
//                  chunk records a chunk (the last may hold fewer), each record the block's
//                  BlockOctree::NodeCount(b) nodes as (vmin, vmax) in the sample type; an empty
//                  node (beyond the volume) is stored as (largest, lowest) value. A constant
//                  block's octree follows from its value (its BONO leaf) and is not stored.
//   chunk table: Checksum64 of each chunk's bytes (u64 each)
//   footer (16 B): Checksum64 of the chunk table (u64), end magic "VXSPAEND"
// Open() reads and verifies header, BONO tree, chunk table and footer; ReadOctree() reads the chunk
// holding one block's octree (about 2 KiB) and verifies its checksum. Every corruption is a
// one-line Status naming the file.
// The file is published atomically (".tmp", fsync, rename, fsync of the directory).
// Thread safety: a SpatialIndexFile is immutable after Open(); its methods are safe to call concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "index/spatial/block_octree.h"
#include "index/spatial/bono_tree.h"
#include "voxstore/progress.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "storage/blocks/block_file_reader.h"
#include "storage/blocks/block_grid.h"
#include "voxstore/file_system.h"

namespace voxstore::index {

// "spatial4.vxs" / "spatial8.vxs": the spatial index file of the block file of block size b.
std::string SpatialIndexFileName(int b);

struct SpatialIndexSummary {
  uint64_t bono_bytes = 0;    // the BONO tree as stored
  uint64_t octree_bytes = 0;  // the stored octree records (without the chunk table)
  uint64_t file_bytes = 0;
};

// Reads every block of `blocks` (in ID order), builds the BONO tree from the block table's ranges
// and each block's octree, and publishes them at `path`. Progress counts blocks.
Result<SpatialIndexSummary> WriteSpatialIndexFile(FileSystem* fs, const std::string& path,
                                                  const BlockFileReader& blocks, Progress* progress = NoProgress());

class SpatialIndexFile {
 public:
  // Opens `path`, which must describe `grid`'s blocks of `type`.
  static Result<std::unique_ptr<SpatialIndexFile>> Open(FileSystem* fs, const std::string& path,
                                                        const BlockGrid& grid, ScalarType type);

  const std::string& path() const { return file_->path(); }
  const BonoTree& bono() const { return bono_; }
  // Block `id`'s octree, as built by BlockOctree::Build at ingest; nullopt for a constant block,
  // whose octree the caller builds from its samples (no I/O). REQUIRES: id < the block count.
  Result<std::optional<BlockOctree>> ReadOctree(uint32_t id) const;
  SpatialIndexSummary summary() const { return summary_; }

 private:
  SpatialIndexFile() = default;

  std::unique_ptr<ReadableFile> file_;
  BonoTree bono_;
  int b_ = 8;
  ScalarType type_ = ScalarType::kUint8;
  uint64_t per_chunk_ = 1;
  uint64_t records_ = 0;
  uint64_t records_offset_ = 0;
  std::vector<uint64_t> chunk_checksums_;
  // Per 64 blocks: which are stored (bit i: block 64·g + i) and how many are stored before them.
  std::vector<uint64_t> stored_mask_;
  std::vector<uint64_t> stored_before_;
  SpatialIndexSummary summary_;
};

}  // namespace voxstore::index
