#include "storage/store/blob_file.h"

#include <algorithm>
#include <cstring>

#include "storage/base/checksum.h"
#include "storage/base/endian.h"

namespace voxstore {
namespace {

constexpr char kBlobMagic[8] = {'V', 'O', 'X', 'S', 'B', 'L', 'O', 'B'};
constexpr uint32_t kBlobFormatVersion = 1;
constexpr size_t kBlobHeaderBytes = 48;
constexpr size_t kKindOffset = 16;
constexpr size_t kHeaderChecksumOffset = 40;  // checksum of header bytes [0, 40)

Status CheckKind(std::string_view kind) {
  const bool printable = std::all_of(kind.begin(), kind.end(), [](char c) { return c > ' ' && c <= '~'; });
  if (kind.empty() || kind.size() > kMaxBlobKindBytes || !printable) {
    return Status::InvalidArgument("blob kind '" + std::string(kind) + "' must be 1 to 8 printable characters");
  }
  return Status::Ok();
}

}  // namespace

Status WriteBlobFile(FileSystem* fs, const std::string& path, std::string_view kind, std::string_view payload) {
  VOXSTORE_RETURN_IF_ERROR(CheckKind(kind).WithContext(path));
  char header[kBlobHeaderBytes] = {};
  std::memcpy(header, kBlobMagic, sizeof kBlobMagic);
  StoreLE<uint32_t>(header + 8, kBlobFormatVersion);
  std::memcpy(header + kKindOffset, kind.data(), kind.size());
  StoreLE<uint64_t>(header + 24, payload.size());
  StoreLE<uint64_t>(header + 32, Checksum64(payload.data(), payload.size()));
  StoreLE<uint64_t>(header + kHeaderChecksumOffset, Checksum64(header, kHeaderChecksumOffset));
  VOXSTORE_ASSIGN_OR_RETURN(auto file, fs->NewWritableFile(path));
  VOXSTORE_RETURN_IF_ERROR(file->Append(header, sizeof header));
  VOXSTORE_RETURN_IF_ERROR(file->Append(payload.data(), payload.size()));
  VOXSTORE_RETURN_IF_ERROR(file->Sync());
  return file->Close();
}

Result<std::string> ReadBlobFile(FileSystem* fs, const std::string& path, std::string_view kind) {
  Result<std::string> read = ReadFileToString(fs, path);
  if (!read.ok()) return read.status();
  const std::string& bytes = *read;
  auto corrupt = [&](const std::string& what) { return Status::Corruption(path + ": " + what); };
  if (bytes.size() < sizeof kBlobMagic || std::memcmp(bytes.data(), kBlobMagic, sizeof kBlobMagic) != 0) {
    return corrupt("not a voxstore blob file (bad magic)");
  }
  if (bytes.size() < kBlobHeaderBytes) {
    return corrupt("truncated (header needs " + std::to_string(kBlobHeaderBytes) + " bytes, file has " +
                   std::to_string(bytes.size()) + ")");
  }
  const char* h = bytes.data();
  if (LoadLE<uint64_t>(h + kHeaderChecksumOffset) != Checksum64(h, kHeaderChecksumOffset)) {
    return corrupt("blob header checksum mismatch");
  }
  const uint32_t version = LoadLE<uint32_t>(h + 8);
  if (version != kBlobFormatVersion) {
    return Status::Unsupported(path + ": blob format version " + std::to_string(version) +
                               " is not supported (expected " + std::to_string(kBlobFormatVersion) + ")");
  }
  const std::string stored_kind(h + kKindOffset, strnlen(h + kKindOffset, kMaxBlobKindBytes));
  if (stored_kind != kind) {
    return corrupt("holds a '" + stored_kind + "' blob, expected '" + std::string(kind) + "'");
  }
  const uint64_t length = LoadLE<uint64_t>(h + 24);
  const uint64_t have = bytes.size() - kBlobHeaderBytes;
  if (length != have) {
    return corrupt(std::string(have < length ? "truncated" : "oversized") + " (header says " +
                   std::to_string(length) + " payload bytes, file has " + std::to_string(have) + ")");
  }
  if (Checksum64(h + kBlobHeaderBytes, have) != LoadLE<uint64_t>(h + 32)) return corrupt("blob checksum mismatch");
  return bytes.substr(kBlobHeaderBytes);
}

}  // namespace voxstore
