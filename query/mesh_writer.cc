#include "query/mesh_writer.h"

#include <algorithm>
#include <cctype>

#include "query/glb_writer.h"
#include "query/obj_writer.h"
#include "query/ply_writer.h"
#include "query/stl_writer.h"
#include "voxstore/query.h"

namespace voxstore::query {

std::string_view MeshFormatOf(const std::string& path) {
  const size_t dot = path.rfind('.'), slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "ply";
  std::string extension = path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (std::string_view format : {"stl", "obj", "glb"}) {
    if (extension == format) return format;
  }
  return "ply";
}

Result<std::unique_ptr<SpooledMeshWriter>> OpenMeshWriter(FileSystem* fs, const std::string& path, bool normals) {
  const std::string_view format = MeshFormatOf(path);
  auto wrap = [](auto writer) -> Result<std::unique_ptr<SpooledMeshWriter>> {
    if (!writer.ok()) return writer.status();
    return std::unique_ptr<SpooledMeshWriter>(std::move(*writer));
  };
  if (format == "stl") return wrap(StlWriter::ToFile(fs, path, normals));
  if (format == "obj") return wrap(ObjWriter::ToFile(fs, path, normals));
  if (format == "glb") return wrap(GlbWriter::ToFile(fs, path, normals));
  return wrap(PlyWriter::ToFile(fs, path, normals));
}

}  // namespace voxstore::query

namespace voxstore {

Result<std::unique_ptr<MeshSink>> OpenMeshFile(const std::string& path, bool normals, FileSystem* fs) {
  VOXSTORE_ASSIGN_OR_RETURN(auto writer, query::OpenMeshWriter(fs ? fs : DefaultFileSystem(), path, normals));
  return std::unique_ptr<MeshSink>(std::move(writer));
}

}  // namespace voxstore
