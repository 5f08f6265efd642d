// PLY reader for the meshes voxstore writes (query/ply_writer.h): binary little-endian, `element
// vertex` with float x, y, z [+ float nx, ny, nz], `element face` with `list uchar int
// vertex_indices` of triangles. `comment` and `obj_info` lines are skipped. Anything else (ASCII or
// big-endian files, other properties, polygons that are not triangles, indices out of range,
// truncated or trailing data) is an error with a one-line message naming the file and what was
// expected. Used by tests and tools; it reads the whole file into memory.
// Thread safety: free functions without shared state.
#pragma once

#include <string>
#include <string_view>

#include "voxstore/query.h"
#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore::query {

// Parses the bytes of a PLY file; `name` prefixes error messages.
Result<Mesh> ParsePly(std::string_view bytes, const std::string& name);

// Reads and parses the PLY file `path` on `fs`.
Result<Mesh> ReadPly(FileSystem* fs, const std::string& path);

}  // namespace voxstore::query
