// GlbWriter: a MeshSink that writes the mesh as binary glTF 2.0 (.glb), one mesh of one triangle
// primitive in voxel space:
//   12-byte header: magic "glTF", version 2, file length (uint32)
//   JSON chunk: uint32 length, "JSON", the glTF JSON padded with spaces to a multiple of 4
//   BIN chunk:  uint32 length, "BIN\0", the vertex records (float POSITION [+ NORMAL],
//               interleaved, byteStride 12 or 24), then the triangles' uint32 indices
// The POSITION accessor carries the bounds (min/max) glTF requires. NORMAL holds the query's unit
// normals as they are: where the gradient vanishes that is (0, 0, 0), which glTF validators flag
// (no such vertex in the tests' surfaces). A mesh without triangles is a file with one empty scene
// and no BIN chunk. All little-endian.
//
// The JSON, which holds the counts and bounds, comes first, so the mesh is spooled and assembled by
// SpooledMeshWriter (query/spooled_mesh_writer.h: temporary files, atomic publish, memory,
// ownership, thread safety); the spools hold the BIN chunk's bytes as they are.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "query/spooled_mesh_writer.h"

namespace voxstore::query {

class GlbWriter final : public SpooledMeshWriter {
 public:
  // A writer that publishes the mesh as `path` on `fs` when Finish() succeeds.
  static Result<std::unique_ptr<GlbWriter>> ToFile(FileSystem* fs, const std::string& path, bool normals);

 private:
  GlbWriter(const Target& target, bool normals);
  Status Assemble() override;
  std::string Json(uint64_t vertex_bytes, uint64_t index_bytes) const;
};

}  // namespace voxstore::query
