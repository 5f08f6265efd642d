// OpenMeshWriter: the mesh file writer for an output path, chosen by its extension
// (case-insensitive): `.stl` binary STL (query/stl_writer.h), `.obj` Wavefront OBJ
// (query/obj_writer.h), `.glb` binary glTF (query/glb_writer.h), anything else binary PLY
// (query/ply_writer.h). Every one streams through the same spools and memory bound and publishes
// its file atomically (query/spooled_mesh_writer.h).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "query/spooled_mesh_writer.h"

namespace voxstore::query {

// "ply", "stl", "obj" or "glb": the format OpenMeshWriter writes to `path`.
std::string_view MeshFormatOf(const std::string& path);

// A writer that publishes the mesh as `path` on `fs` when Finish() succeeds.
Result<std::unique_ptr<SpooledMeshWriter>> OpenMeshWriter(FileSystem* fs, const std::string& path, bool normals);

}  // namespace voxstore::query
