// One whole buffer as one zstd frame, for the small files of a store that are read whole (the
// metacell map); brick chunks have their own reused contexts (brick_file_writer.h).
// Thread safety: plain functions.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "voxstore/status.h"

namespace voxstore {

Result<std::string> CompressZstdFrame(std::string_view raw, int level);
// Decompresses `stored`, which must hold exactly `raw_bytes` once decompressed; errors name `what`.
Result<std::string> DecompressZstdFrame(std::string_view stored, size_t raw_bytes, const std::string& what);

}  // namespace voxstore
