// Blob files: a small opaque byte string (a serialized compact interval tree, a block index) with
// a header that names its kind and carries its length and an XXH3-64 checksum
// (docs/store_format.md, "Blob file").
//
// WriteBlobFile() writes and syncs the file but does not publish it: blobs live in a step
// directory that the catalog publishes as a whole (storage/store/catalog.h). ReadBlobFile() returns
// the payload only when the file is intact and of the expected kind; otherwise a one-line error
// naming the file ("<path>: blob checksum mismatch", "<path>: truncated (header says 40 payload
// bytes, file has 12)").
// Thread safety: free functions; safe to call concurrently on distinct paths.
#pragma once

#include <string>
#include <string_view>

#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore {

// Longest kind name; kinds are printable ASCII, 1 to kMaxBlobKindBytes characters.
inline constexpr size_t kMaxBlobKindBytes = 8;

// Creates (or truncates) `path` holding `payload` as a blob of `kind`, and syncs it.
Status WriteBlobFile(FileSystem* fs, const std::string& path, std::string_view kind, std::string_view payload);

// Reads the payload of the blob at `path`, checking magic, version, kind, length and checksums.
Result<std::string> ReadBlobFile(FileSystem* fs, const std::string& path, std::string_view kind);

}  // namespace voxstore
