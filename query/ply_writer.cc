#include "query/ply_writer.h"

#include <cstring>

#include "query/default_init_vector.h"

namespace voxstore::query {

PlyWriter::PlyWriter(const Target& target, bool normals)
    : SpooledMeshWriter(target, normals, "PLY int vertex indices", kMaxVertices) {}

Result<std::unique_ptr<PlyWriter>> PlyWriter::ToFile(FileSystem* fs, const std::string& path, bool normals) {
  std::unique_ptr<PlyWriter> writer(new PlyWriter({fs, path, nullptr, ""}, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->Open());
  return writer;
}

Result<std::unique_ptr<PlyWriter>> PlyWriter::ToStream(FileSystem* fs, const std::string& spool_dir,
                                                       std::ostream* out, bool normals) {
  std::unique_ptr<PlyWriter> writer(new PlyWriter({fs, "", out, spool_dir}, normals));
  VOXSTORE_RETURN_IF_ERROR(writer->Open());
  return writer;
}

Status PlyWriter::Assemble() {
  std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment voxstore isosurface\nelement vertex " +
      std::to_string(vertices()) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals()) header += "property float nx\nproperty float ny\nproperty float nz\n";
  header += "element face " + std::to_string(triangles()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  VOXSTORE_RETURN_IF_ERROR(Write(header.data(), header.size()));
  // The vertex spool holds PLY's vertex records; faces gain their list length.
  VOXSTORE_RETURN_IF_ERROR(
      ReadVertices([&](const char* records, size_t count) { return Write(records, count * vertex_record_bytes()); }));
  DefaultInitVector<char> faces;
  return ReadTriangles([&](const char* records, size_t count) {
    faces.resize(count * 13);
    for (size_t t = 0; t < count; ++t) {
      faces[13 * t] = 3;
      // uint32 indices below kMaxVertices are PLY's int32 bytes as they are.
      std::memcpy(faces.data() + 13 * t + 1, records + 12 * t, 12);
    }
    return Write(faces.data(), faces.size());
  });
}

}  // namespace voxstore::query
