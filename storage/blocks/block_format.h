// The on-disk layout of a block file (docs/block_format.md): header, payloads, block table, footer.
// All integers and floats little-endian. Stored on disk: never change a field without bumping
// kBlockFileVersion.
//
//   header (64 B) | payload of each non-constant block, in ID order | table (32 B per block) | footer (32 B)
//
// Encode/Decode helpers are pure functions; thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"

namespace voxstore {

inline constexpr char kBlockFileMagic[8] = {'V', 'X', 'B', 'L', 'O', 'C', 'K', '1'};
inline constexpr char kBlockFileEndMagic[8] = {'V', 'X', 'B', 'L', 'K', 'E', 'N', 'D'};
inline constexpr uint32_t kBlockFileVersion = 1;
inline constexpr size_t kBlockFileHeaderBytes = 64;
inline constexpr size_t kBlockTableEntryBytes = 32;
inline constexpr size_t kBlockFileFooterBytes = 32;

struct BlockFileHeader {
  ScalarType type = ScalarType::kUint8;
  int b = 8;
  Dims dims;
  uint64_t block_count = 0;
};

// One block's entry in the table. A constant block (vmin == vmax) has payload_offset 0 and no payload.
struct BlockTableEntry {
  uint64_t payload_offset = 0;
  double vmin = 0, vmax = 0;
  uint64_t checksum = 0;  // Checksum64 of the payload bytes as stored; 0 for a constant block
  bool constant() const { return payload_offset == 0; }
};

struct BlockFileFooter {
  uint64_t table_offset = 0;
  uint64_t table_checksum = 0;  // Checksum64 of all table bytes
};

// "blocks4.vxb" / "blocks8.vxb": the name of the block file of block size b in a time step's
// directory (or any block directory).
std::string BlockFileName(int b);

// Encoders write exactly k*Bytes bytes into dst.
void EncodeBlockFileHeader(const BlockFileHeader& header, char* dst);
void EncodeBlockTableEntry(const BlockTableEntry& entry, char* dst);
void EncodeBlockFileFooter(const BlockFileFooter& footer, char* dst);

// Decoders check magic, version, header checksum and field ranges; errors name `what` (the file).
Result<BlockFileHeader> DecodeBlockFileHeader(const char* src, const std::string& what);
BlockTableEntry DecodeBlockTableEntry(const char* src);
Result<BlockFileFooter> DecodeBlockFileFooter(const char* src, const std::string& what);

}  // namespace voxstore
