// Mesh: an indexed triangle mesh held in memory (voxel-space vertices, DESIGN.md).
//
// What MemoryMeshSink collects and ReadPly returns. Triangles index into the vertex arrays;
// vertices are shared between the triangles that use them.
// Thread safety: plain value type.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace voxstore::query {

struct Mesh {
  std::vector<float> positions;     // x, y, z per vertex
  std::vector<float> normals;       // nx, ny, nz per vertex, or empty when the mesh has none
  std::vector<uint32_t> triangles;  // three vertex indices per triangle

  size_t vertex_count() const { return positions.size() / 3; }
  size_t triangle_count() const { return triangles.size() / 3; }
  bool has_normals() const { return !normals.empty(); }
};

}  // namespace voxstore::query
