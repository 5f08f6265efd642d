// Byte layout of a brick file: the data file of one time step, holding fixed-size records (encoded
// metacells, storage/metacell/metacell_grid.h) in the store's global order, grouped into chunks.
// docs/store_format.md is the normative spec; this header is its code.
//
//   header (64 bytes) | pad | chunk 0 | pad | chunk 1 | ... | chunk table | footer (72 bytes)
//
// Each chunk holds `records_per_chunk` records (the last one the remainder), stored raw or as one
// zstd frame, and carries an XXH3-64 checksum of its stored bytes in the chunk table. Without
// compression every chunk starts at a multiple of kDirectIoAlignment (4 KiB), so a range of chunks
// is an aligned direct read with no bytes of other chunks; compressed chunks are packed.
// All integers little-endian. Thread safety: plain values and pure functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "voxstore/status.h"
#include "voxstore/store.h"

namespace voxstore {

inline constexpr char kBrickMagic[8] = {'V', 'O', 'X', 'B', 'R', 'I', 'C', 'K'};
inline constexpr uint32_t kBrickFormatVersion = 1;
inline constexpr size_t kBrickHeaderBytes = 64;
inline constexpr size_t kBrickFooterBytes = 72;
inline constexpr size_t kChunkEntryBytes = 24;
// Default target size of a chunk's raw bytes.
inline constexpr size_t kDefaultChunkBytes = 64 << 10;
// Largest raw chunk a writer accepts (records_per_chunk × record_bytes).
inline constexpr size_t kMaxChunkBytes = 256 << 20;

// Alignment of chunk offsets: 4 KiB without compression, 1 (packed) with it.
size_t ChunkAlignment(Compression compression);

// Fields shared by header and footer.
struct BrickLayout {
  uint32_t record_bytes = 0;
  uint32_t records_per_chunk = 0;
  Compression compression = Compression::kNone;
};

struct ChunkEntry {
  uint64_t offset = 0;        // file offset of the chunk's stored bytes
  uint32_t stored_bytes = 0;  // bytes on disk (== raw_bytes without compression)
  uint32_t raw_bytes = 0;     // bytes of records once decompressed
  uint64_t checksum = 0;      // Checksum64 of the stored bytes
};

struct BrickFooter {
  uint32_t format_version = kBrickFormatVersion;
  BrickLayout layout;
  uint64_t record_count = 0;
  uint64_t chunk_table_offset = 0;
  uint64_t chunk_table_bytes = 0;
  uint64_t chunk_table_checksum = 0;
  uint64_t file_size = 0;
};

// Encoders write exactly kBrickHeaderBytes / kChunkEntryBytes / kBrickFooterBytes bytes.
void EncodeBrickHeader(const BrickLayout& layout, char* out);
void EncodeChunkEntry(const ChunkEntry& entry, char* out);
void EncodeBrickFooter(const BrickFooter& footer, char* out);

// Decoders check magic and checksums; errors are one line without the file name (callers add it).
Result<BrickLayout> DecodeBrickHeader(const char* in);
ChunkEntry DecodeChunkEntry(const char* in);
Result<BrickFooter> DecodeBrickFooter(const char* in);
// True when the 8 bytes at `in` are kBrickMagic.
bool HasBrickMagic(const char* in);

}  // namespace voxstore
