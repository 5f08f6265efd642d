#include "storage/store/brick_format.h"

#include <cstring>
#include <string>

#include "storage/base/aligned_buffer.h"
#include "storage/base/checksum.h"
#include "storage/base/endian.h"

namespace voxstore {
namespace {

constexpr size_t kChecksummedBytes = 56;  // header and footer: checksum of bytes [0, 56) at 56

Status CheckVersionAndCompression(uint32_t version, uint8_t compression) {
  if (version != kBrickFormatVersion) {
    return Status::Unsupported("format version " + std::to_string(version) + " is not supported (expected " +
                               std::to_string(kBrickFormatVersion) + ")");
  }
  if (compression > static_cast<uint8_t>(Compression::kZstd)) {
    return Status::Corruption("unknown compression " + std::to_string(compression));
  }
  return Status::Ok();
}

}  // namespace

std::string_view CompressionName(Compression compression) {
  return compression == Compression::kZstd ? "zstd" : "none";
}

std::optional<Compression> ParseCompression(std::string_view name) {
  if (name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  return std::nullopt;
}

size_t ChunkAlignment(Compression compression) {
  return compression == Compression::kNone ? kDirectIoAlignment : 1;
}

bool HasBrickMagic(const char* in) { return std::memcmp(in, kBrickMagic, sizeof kBrickMagic) == 0; }

void EncodeBrickHeader(const BrickLayout& layout, char* out) {
  std::memset(out, 0, kBrickHeaderBytes);
  std::memcpy(out, kBrickMagic, sizeof kBrickMagic);
  StoreLE<uint32_t>(out + 8, kBrickFormatVersion);
  StoreLE<uint32_t>(out + 12, layout.record_bytes);
  StoreLE<uint32_t>(out + 16, layout.records_per_chunk);
  out[20] = static_cast<char>(layout.compression);
  StoreLE<uint64_t>(out + kChecksummedBytes, Checksum64(out, kChecksummedBytes));
}

Result<BrickLayout> DecodeBrickHeader(const char* in) {
  if (!HasBrickMagic(in)) return Status::Corruption("not a voxstore brick file (bad magic)");
  if (LoadLE<uint64_t>(in + kChecksummedBytes) != Checksum64(in, kChecksummedBytes)) {
    return Status::Corruption("header checksum mismatch");
  }
  const auto compression = static_cast<uint8_t>(in[20]);
  VOXSTORE_RETURN_IF_ERROR(CheckVersionAndCompression(LoadLE<uint32_t>(in + 8), compression));
  BrickLayout layout;
  layout.record_bytes = LoadLE<uint32_t>(in + 12);
  layout.records_per_chunk = LoadLE<uint32_t>(in + 16);
  layout.compression = static_cast<Compression>(compression);
  return layout;
}

void EncodeChunkEntry(const ChunkEntry& entry, char* out) {
  StoreLE<uint64_t>(out, entry.offset);
  StoreLE<uint32_t>(out + 8, entry.stored_bytes);
  StoreLE<uint32_t>(out + 12, entry.raw_bytes);
  StoreLE<uint64_t>(out + 16, entry.checksum);
}

ChunkEntry DecodeChunkEntry(const char* in) {
  ChunkEntry entry;
  entry.offset = LoadLE<uint64_t>(in);
  entry.stored_bytes = LoadLE<uint32_t>(in + 8);
  entry.raw_bytes = LoadLE<uint32_t>(in + 12);
  entry.checksum = LoadLE<uint64_t>(in + 16);
  return entry;
}

void EncodeBrickFooter(const BrickFooter& footer, char* out) {
  std::memset(out, 0, kBrickFooterBytes);
  StoreLE<uint32_t>(out, footer.format_version);
  StoreLE<uint32_t>(out + 4, footer.layout.record_bytes);
  StoreLE<uint64_t>(out + 8, footer.record_count);
  StoreLE<uint32_t>(out + 16, footer.layout.records_per_chunk);
  out[20] = static_cast<char>(footer.layout.compression);
  StoreLE<uint64_t>(out + 24, footer.chunk_table_offset);
  StoreLE<uint64_t>(out + 32, footer.chunk_table_bytes);
  StoreLE<uint64_t>(out + 40, footer.chunk_table_checksum);
  StoreLE<uint64_t>(out + 48, footer.file_size);
  StoreLE<uint64_t>(out + kChecksummedBytes, Checksum64(out, kChecksummedBytes));
  std::memcpy(out + 64, kBrickMagic, sizeof kBrickMagic);
}

Result<BrickFooter> DecodeBrickFooter(const char* in) {
  if (!HasBrickMagic(in + 64)) return Status::Corruption("not a voxstore brick file (bad magic)");
  if (LoadLE<uint64_t>(in + kChecksummedBytes) != Checksum64(in, kChecksummedBytes)) {
    return Status::Corruption("footer checksum mismatch");
  }
  const auto compression = static_cast<uint8_t>(in[20]);
  BrickFooter footer;
  footer.format_version = LoadLE<uint32_t>(in);
  VOXSTORE_RETURN_IF_ERROR(CheckVersionAndCompression(footer.format_version, compression));
  footer.layout.record_bytes = LoadLE<uint32_t>(in + 4);
  footer.record_count = LoadLE<uint64_t>(in + 8);
  footer.layout.records_per_chunk = LoadLE<uint32_t>(in + 16);
  footer.layout.compression = static_cast<Compression>(compression);
  footer.chunk_table_offset = LoadLE<uint64_t>(in + 24);
  footer.chunk_table_bytes = LoadLE<uint64_t>(in + 32);
  footer.chunk_table_checksum = LoadLE<uint64_t>(in + 40);
  footer.file_size = LoadLE<uint64_t>(in + 48);
  return footer;
}

}  // namespace voxstore
