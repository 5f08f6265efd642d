// PlyWriter: a MeshSink that writes the mesh as binary little-endian PLY (DESIGN.md, mesh output):
//   element vertex N: float x, y, z (voxel space) [+ float nx, ny, nz when written with normals]
//   element face M:   list uchar int vertex_indices (always 3 indices)
//
// The header needs N and M, which are known only at the end: the mesh is spooled and assembled
// by SpooledMeshWriter (query/spooled_mesh_writer.h: temporary files, atomic publish, memory,
// ownership and thread safety); assembly adds one buffer of PLY faces per batch of spooled triangles.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include "query/spooled_mesh_writer.h"

namespace voxstore::query {

class PlyWriter final : public SpooledMeshWriter {
 public:
  // PLY's `int` vertex indices address at most this many vertices.
  static constexpr uint64_t kMaxVertices = 2147483647;

  // A writer that publishes the mesh as `path` on `fs` when Finish() succeeds.
  static Result<std::unique_ptr<PlyWriter>> ToFile(FileSystem* fs, const std::string& path, bool normals);
  // A writer that writes the mesh to *out in Finish(), spooling in directory `spool_dir` of `fs`.
  static Result<std::unique_ptr<PlyWriter>> ToStream(FileSystem* fs, const std::string& spool_dir,
                                                     std::ostream* out, bool normals);

 private:
  PlyWriter(const Target& target, bool normals);
  Status Assemble() override;
};

}  // namespace voxstore::query
