#include "storage/blocks/block_file_reader.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <string>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"

namespace voxstore {
namespace {

Status ReadExactly(const ReadableFile& file, uint64_t offset, void* buf, size_t n, const std::string& what) {
  VOXSTORE_ASSIGN_OR_RETURN(size_t got, file.ReadAt(offset, buf, n));
  if (got != n) {
    return Status::Corruption(file.path() + ": " + what + " truncated (read " + std::to_string(got) + " of " +
                              std::to_string(n) + " bytes at offset " + std::to_string(offset) + ")");
  }
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<BlockFileReader>> BlockFileReader::Open(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewReadableFile(path));
  const uint64_t size = file->Size();
  if (size < kBlockFileHeaderBytes + kBlockFileFooterBytes) {
    return Status::Corruption(path + ": " + std::to_string(size) + " bytes is too short for a block file");
  }
  char header_bytes[kBlockFileHeaderBytes];
  VOXSTORE_RETURN_IF_ERROR(ReadExactly(*file, 0, header_bytes, sizeof(header_bytes), "header"));
  VOXSTORE_ASSIGN_OR_RETURN(BlockFileHeader header, DecodeBlockFileHeader(header_bytes, path));
  char footer_bytes[kBlockFileFooterBytes];
  VOXSTORE_RETURN_IF_ERROR(
      ReadExactly(*file, size - kBlockFileFooterBytes, footer_bytes, sizeof(footer_bytes), "footer"));
  VOXSTORE_ASSIGN_OR_RETURN(BlockFileFooter footer, DecodeBlockFileFooter(footer_bytes, path));

  const uint64_t table_bytes = header.block_count * kBlockTableEntryBytes;
  if (footer.table_offset < kBlockFileHeaderBytes || footer.table_offset + table_bytes + kBlockFileFooterBytes != size) {
    return Status::Corruption(path + ": block table at offset " + std::to_string(footer.table_offset) +
                              " does not fit a file of " + std::to_string(size) + " bytes");
  }
  std::string table_data(table_bytes, '\0');
  VOXSTORE_RETURN_IF_ERROR(ReadExactly(*file, footer.table_offset, table_data.data(), table_bytes, "block table"));
  if (!ChecksumMatches(footer.table_checksum, table_data.data(), table_bytes)) {
    return Status::Corruption(path + ": block table checksum mismatch");
  }

  const BlockGrid grid(header.dims, header.b);
  const uint64_t payload = grid.ValueCount() * ScalarSize(header.type);
  std::vector<BlockTableEntry> table(header.block_count);
  for (uint64_t id = 0; id < header.block_count; ++id) {
    table[id] = DecodeBlockTableEntry(&table_data[id * kBlockTableEntryBytes]);
    const BlockTableEntry& e = table[id];
    const bool bad_offset = !e.constant() && (e.payload_offset < kBlockFileHeaderBytes ||
                                              e.payload_offset + payload > footer.table_offset);
    if (bad_offset || (e.constant() && e.vmin != e.vmax) || !(e.vmin <= e.vmax)) {
      BlockFileReader probe(nullptr, grid, header.type, {});
      return Status::Corruption(path + ": " + probe.DescribeBlock(static_cast<uint32_t>(id)) +
                                " has an invalid table entry");
    }
  }
  return std::unique_ptr<BlockFileReader>(
      new BlockFileReader(std::move(file), grid, header.type, std::move(table)));
}

std::string BlockFileReader::DescribeBlock(uint32_t id) const {
  auto c = grid_.Coords(id);
  return "block " + std::to_string(id) + " (" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," +
         std::to_string(c[2]) + ")";
}

Status BlockFileReader::ReadBlock(uint32_t id, void* out) const {
  assert(id < table_.size());
  const BlockTableEntry& e = table_[id];
  const size_t n = grid_.ValueCount();
  if (e.constant()) {
    VisitScalarType(type_, [&]<typename T>() {
      std::fill_n(static_cast<T*>(out), n, static_cast<T>(e.vmin));
    });
    return Status::Ok();
  }
  VOXSTORE_RETURN_IF_ERROR(ReadExactly(*file_, e.payload_offset, out, PayloadBytes(), DescribeBlock(id)));
  if (!ChecksumMatches(e.checksum, out, PayloadBytes())) {
    return Status::Corruption(path() + ": " + DescribeBlock(id) + " checksum mismatch");
  }
  ToNativeEndian(out, n, ScalarSize(type_), Endian::kLittle);
  return Status::Ok();
}

Status BlockFileReader::ReadBlockAsFloat(uint32_t id, float* out) const {
  const size_t n = grid_.ValueCount();
  if (type_ == ScalarType::kFloat32) return ReadBlock(id, out);
  return VisitScalarType(type_, [&]<typename T>() -> Status {
    std::vector<T> raw(n);
    VOXSTORE_RETURN_IF_ERROR(ReadBlock(id, raw.data()));
    std::copy(raw.begin(), raw.end(), out);
    return Status::Ok();
  });
}

}  // namespace voxstore
