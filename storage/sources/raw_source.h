// Headerless raw volumes: `x.raw`, or compressed as a whole `x.raw.zst` (zstd) / `x.raw.gz` (gzip).
// Samples are x fastest, then y, then z, in RawLayout::endian order after RawLayout::header_bytes
// (counted in the decompressed bytes for a compressed file). Dimensions and type come from the
// RawLayout or, where it leaves them out, from the file name convention `name_NXxNYxNZ_type...`
// (e.g. bonsai_256x256x256_uint8.raw.zst, pcasl_52x68x20_uint16_t00.raw.zst).
//
// An uncompressed file must be exactly header + data bytes long; a compressed one must decode to
// exactly that many bytes (checked when the last slice is read). Compressed sources stream and
// restart from the file start when asked to go back in z.
//
// The returned source owns its file; it is not thread-safe.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore {

struct RawNameInfo {
  Dims dims;
  ScalarType type;
};

// Finds "_NXxNYxNZ_type" in the last path component, followed by '_', '.' or the end of the name;
// type is one of uint8, uint16, int16, float32. nullopt when the name does not follow the convention.
std::optional<RawNameInfo> ParseRawFileName(const std::string& path);

// Opens a raw file as described above. Errors name the file: unknown dims or type, a wrong size
// ("x.raw: size 1000 bytes, expected 1024 (8x8x8 uint16 + 0 header bytes)"), compressed data that
// ends early or is corrupt.
Result<std::unique_ptr<VolumeSource>> OpenRawSource(FileSystem* fs, const std::string& path,
                                                    const RawLayout& layout);

}  // namespace voxstore
