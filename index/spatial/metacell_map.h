// MetacellMap: the spatial side of a time step, written at every ingest beside the bricks
// (docs/store_format.md, "Metacell map"). It tells a renderer or a box read-back where every
// metacell of the grid is, without a pass over the step:
//  - the BONO tree over the metacell grid (dissertation §5.2.1), whose leaves hold each metacell's
//    (vmin, vmax) — for a constant metacell its one value, which is stored nowhere else;
//  - which metacells this brick file holds (a bitmap over the grid) and, for each of them, its
//    record's position in the brick file (the location table, in metacell-id order);
//  - for each of them too, the ranges of its sub-blocks of every renderer block size b < m (4³ and 8³
//    cells), so a renderer's blocks smaller than a metacell have exact ranges without a read.
// In a plain store the bitmap marks exactly the non-constant metacells; in a partitioned store each
// partition's map marks the metacells of its own bricks and the BONO tree covers the whole grid, so
// the maps of all partitions together locate every metacell.
//
// File layout (little-endian; stored on disk: never change a field without bumping the version):
//   header (64 B): magic "VXMCMAP1", version (u32), m (u32), sample type (u32), compression (u32),
//                  metacell count (u64), BONO bytes (u64), held metacells (u64), payload bytes (u64),
//                  Checksum64 of the 56 bytes before it (u64)
//   payload: what follows down to the footer, stored as it is or (compression zstd, as the store's
//            bricks are) as one zstd frame of `payload bytes` once decompressed:
//   BONO tree: BonoTree::Serialize() (its own magic and checksum)
//   bitmap: ceil(count / 64) u64 words, bit i of word w set when metacell 64·w + i is held
//   locations: one u32 per held metacell, in id order: its record index in the brick file
//   sub-block ranges: per held metacell, in id order, SubBlockCount(m) ranges (vmin, vmax as two
//                  samples of the type): for each b of SubBlockSizes(m) in order, its (m/b)³
//                  sub-blocks, sub-block (i, j, k) at index i + (m/b)·(j + (m/b)·k)
//   footer (16 B): Checksum64 of the payload as stored (u64), end magic "VXMCMEND"
// The file is written to "<path>.tmp", synced and renamed into place.
// Thread safety: immutable after Open(); every method may be called concurrently.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "index/spatial/bono_tree.h"
#include "index/spatial/value_range.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"
#include "storage/metacell/metacell_grid.h"
#include "storage/store/brick_format.h"

namespace voxstore::index {

// "metacells": the map's file name in a step directory (or a partition's step directory).
inline constexpr char kMetacellMapFileName[] = "metacells";

// The renderer block sizes (4, 8) below m, in increasing order: {} for m = 4, {4} for 8, {4, 8} for 16.
std::vector<int> SubBlockSizes(int m);
// Sub-block ranges stored per held metacell: the sum of (m/b)³ over SubBlockSizes(m).
int SubBlockCount(int m);
// Index of the first sub-block of size b among a metacell's sub-block ranges.
int FirstSubBlock(int m, int b);
// Encodes the SubBlockCount(m) sub-block ranges of a metacell record into `out` (as stored).
void EncodeSubBlockRanges(const char* record, const MetacellGrid& grid, ScalarType type, char* out);

struct MetacellMapSummary {
  uint64_t bono_bytes = 0;      // the BONO tree as stored
  uint64_t location_bytes = 0;  // bitmap and location table
  uint64_t file_bytes = 0;
};

class MetacellMap {
 public:
  // Writes the map of a brick file to `path`: `ranges[id]` is metacell id's (vmin, vmax) for every
  // metacell of `grid` (constant ones included), `record_order[r]` the id of the brick file's
  // record r, `sub_blocks` the encoded sub-block ranges (EncodeSubBlockRanges) of every non-constant
  // metacell in id order. REQUIRES: ranges.size() == grid.total(); record ids distinct, < grid.total()
  // and of non-constant metacells.
  static Result<MetacellMapSummary> Write(FileSystem* fs, const std::string& path, const MetacellGrid& grid,
                                          ScalarType type, std::span<const ValueRange> ranges,
                                          std::span<const uint32_t> record_order, std::span<const char> sub_blocks,
                                          Compression compression = Compression::kNone, int zstd_level = 3);
  // Opens `path`, which must describe `grid` and `type`; every corruption is one line naming it.
  static Result<std::unique_ptr<MetacellMap>> Open(FileSystem* fs, const std::string& path, const MetacellGrid& grid,
                                                   ScalarType type);

  const BonoTree& bono() const { return bono_; }
  // Metacell id's (vmin, vmax). REQUIRES: id < the metacell count.
  ValueRange range(uint32_t id) const { return ranges_[id]; }
  // The record index of metacell id in this map's brick file, or nullopt when the file does not
  // hold it (a constant metacell, or one of another partition).
  std::optional<uint64_t> RecordOf(uint32_t id) const {
    const uint64_t word = held_[id / 64], bit = uint64_t{1} << (id % 64);
    if (!(word & bit)) return std::nullopt;
    return locations_[held_before_[id / 64] + static_cast<uint64_t>(__builtin_popcountll(word & (bit - 1)))];
  }
  uint64_t held() const { return locations_.size(); }
  // The range of sub-block `index` (see the layout above) of metacell id, exact when this file holds
  // the metacell, else the metacell's range (a constant metacell's sub-blocks are constant).
  ValueRange SubBlockRange(uint32_t id, int index) const;
  MetacellMapSummary summary() const { return summary_; }

 private:
  MetacellMap() = default;

  BonoTree bono_;
  std::vector<ValueRange> ranges_;       // per metacell, from the BONO leaves
  std::vector<uint64_t> held_;           // the bitmap
  std::vector<uint64_t> held_before_;    // per bitmap word: held metacells before it
  std::vector<uint32_t> locations_;      // record index per held metacell, id order
  std::string sub_blocks_;               // the stored sub-block ranges
  ScalarType type_ = ScalarType::kUint8;
  int sub_count_ = 0;
  MetacellMapSummary summary_;
};

}  // namespace voxstore::index
