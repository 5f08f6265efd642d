// ObjWriter: a MeshSink that writes the mesh as Wavefront OBJ text: a comment line, one
// `v x y z` line per vertex (voxel space), with normals one `vn nx ny nz` line per vertex, then one
// `f a b c` line per triangle (1-based vertex numbers; `f a//a b//b c//c` with normals). Numbers
// are written in the shortest form that reads back as the same float.
//
// OBJ needs no counts, but its vertices must all come before the faces and the file must appear
// whole or not at all: it is spooled and assembled by SpooledMeshWriter
// (query/spooled_mesh_writer.h: temporary files, atomic publish, memory, ownership, thread safety);
// assembly adds the text of one batch of spooled records (a few MiB).
#pragma once

#include <memory>
#include <string>

#include "query/spooled_mesh_writer.h"

namespace voxstore::query {

class ObjWriter final : public SpooledMeshWriter {
 public:
  // A writer that publishes the mesh as `path` on `fs` when Finish() succeeds.
  static Result<std::unique_ptr<ObjWriter>> ToFile(FileSystem* fs, const std::string& path, bool normals);

 private:
  ObjWriter(const Target& target, bool normals);
  Status Assemble() override;
};

}  // namespace voxstore::query
