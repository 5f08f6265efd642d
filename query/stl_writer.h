// StlWriter: a MeshSink that writes the mesh as binary STL: an 80-byte header (not starting with
// "solid", which would announce ASCII STL), a uint32 triangle count, then per triangle 50 bytes:
// float normal[3], three float vertices[3] (voxel space), uint16 0; all little-endian. STL has no
// shared vertices: each triangle carries its coordinates, and the normal is the unit normal of its
// vertex order (right-handed; zero for a degenerate triangle).
//
// Spooled and assembled by SpooledMeshWriter (query/spooled_mesh_writer.h: temporary files,
// atomic publish, ownership, thread safety). Assembly looks the triangles' vertices up in the
// vertex spool through a small page cache (kCachePages pages of kPageVertices vertices: 3 MiB, 6
// with normals), since the vertices of a mesh may not fit in memory, and encodes one batch of
// spooled triangles at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "query/spooled_mesh_writer.h"

namespace voxstore::query {

class StlWriter final : public SpooledMeshWriter {
 public:
  static constexpr size_t kPageVertices = 4096;
  static constexpr size_t kCachePages = 64;
  // The uint32 triangle count limits a file to this many triangles.
  static constexpr uint64_t kMaxTriangles = 4294967295u;

  // A writer that publishes the mesh as `path` on `fs` when Finish() succeeds.
  static Result<std::unique_ptr<StlWriter>> ToFile(FileSystem* fs, const std::string& path, bool normals);

 private:
  StlWriter(const Target& target, bool normals);
  Status Assemble() override;
};

}  // namespace voxstore::query
