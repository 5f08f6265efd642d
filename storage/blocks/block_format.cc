#include "storage/blocks/block_format.h"

#include <cstring>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"
#include "storage/blocks/block_grid.h"

namespace voxstore {
namespace {

constexpr size_t kHeaderChecksumOffset = 56;

}  // namespace

std::string BlockFileName(int b) { return "blocks" + std::to_string(b) + ".vxb"; }

void EncodeBlockFileHeader(const BlockFileHeader& header, char* dst) {
  std::memset(dst, 0, kBlockFileHeaderBytes);
  std::memcpy(dst, kBlockFileMagic, 8);
  StoreLE<uint32_t>(dst + 8, kBlockFileVersion);
  dst[12] = static_cast<char>(header.type);
  dst[13] = static_cast<char>(header.b);
  StoreLE<int64_t>(dst + 16, header.dims.x);
  StoreLE<int64_t>(dst + 24, header.dims.y);
  StoreLE<int64_t>(dst + 32, header.dims.z);
  StoreLE<uint64_t>(dst + 40, header.block_count);
  StoreLE<uint64_t>(dst + kHeaderChecksumOffset, Checksum64(dst, kHeaderChecksumOffset));
}

void EncodeBlockTableEntry(const BlockTableEntry& entry, char* dst) {
  StoreLE<uint64_t>(dst, entry.payload_offset);
  StoreLE<double>(dst + 8, entry.vmin);
  StoreLE<double>(dst + 16, entry.vmax);
  StoreLE<uint64_t>(dst + 24, entry.checksum);
}

void EncodeBlockFileFooter(const BlockFileFooter& footer, char* dst) {
  std::memset(dst, 0, kBlockFileFooterBytes);
  StoreLE<uint64_t>(dst, footer.table_offset);
  StoreLE<uint64_t>(dst + 8, footer.table_checksum);
  std::memcpy(dst + 24, kBlockFileEndMagic, 8);
}

Result<BlockFileHeader> DecodeBlockFileHeader(const char* src, const std::string& what) {
  if (std::memcmp(src, kBlockFileMagic, 8) != 0) {
    return Status::Corruption(what + ": not a block file (bad magic)");
  }
  if (!ChecksumMatches(LoadLE<uint64_t>(src + kHeaderChecksumOffset), src, kHeaderChecksumOffset)) {
    return Status::Corruption(what + ": header checksum mismatch");
  }
  const uint32_t version = LoadLE<uint32_t>(src + 8);
  if (version != kBlockFileVersion) {
    return Status::Unsupported(what + ": block file version " + std::to_string(version) + ", expected " +
                               std::to_string(kBlockFileVersion));
  }
  BlockFileHeader h;
  const auto type = static_cast<uint8_t>(src[12]);
  if (type < static_cast<uint8_t>(ScalarType::kUint8) || type > static_cast<uint8_t>(ScalarType::kFloat32)) {
    return Status::Corruption(what + ": unknown scalar type " + std::to_string(type));
  }
  h.type = static_cast<ScalarType>(type);
  h.b = static_cast<uint8_t>(src[13]);
  h.dims = {LoadLE<int64_t>(src + 16), LoadLE<int64_t>(src + 24), LoadLE<int64_t>(src + 32)};
  h.block_count = LoadLE<uint64_t>(src + 40);
  VOXSTORE_RETURN_IF_ERROR(BlockGrid::Validate(h.dims, h.b).WithContext(what));
  if (h.block_count != static_cast<uint64_t>(BlockGrid(h.dims, h.b).total())) {
    return Status::Corruption(what + ": header says " + std::to_string(h.block_count) + " blocks, expected " +
                              std::to_string(BlockGrid(h.dims, h.b).total()));
  }
  return h;
}

BlockTableEntry DecodeBlockTableEntry(const char* src) {
  BlockTableEntry e;
  e.payload_offset = LoadLE<uint64_t>(src);
  e.vmin = LoadLE<double>(src + 8);
  e.vmax = LoadLE<double>(src + 16);
  e.checksum = LoadLE<uint64_t>(src + 24);
  return e;
}

Result<BlockFileFooter> DecodeBlockFileFooter(const char* src, const std::string& what) {
  if (std::memcmp(src + 24, kBlockFileEndMagic, 8) != 0) {
    return Status::Corruption(what + ": bad footer magic (truncated block file?)");
  }
  BlockFileFooter f;
  f.table_offset = LoadLE<uint64_t>(src);
  f.table_checksum = LoadLE<uint64_t>(src + 8);
  return f;
}

}  // namespace voxstore
