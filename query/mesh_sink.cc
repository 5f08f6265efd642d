#include "voxstore/query.h"

#include <string>

namespace voxstore {
namespace {

Status CheckVertexArrays(std::span<const float> positions, std::span<const float> normals) {
  if (positions.size() % 3 != 0) {
    return Status::InvalidArgument("mesh vertices: " + std::to_string(positions.size()) +
                                   " coordinates; expected a multiple of 3");
  }
  if (!normals.empty() && normals.size() != positions.size()) {
    return Status::InvalidArgument("mesh normals: " + std::to_string(normals.size()) + " components; expected " +
                                   std::to_string(positions.size()));
  }
  return Status::Ok();
}

Status CheckTriangleArray(std::span<const uint32_t> indices) {
  if (indices.size() % 3 != 0) {
    return Status::InvalidArgument("mesh triangles: " + std::to_string(indices.size()) +
                                   " indices; expected a multiple of 3");
  }
  return Status::Ok();
}

}  // namespace

Status CountingMeshSink::AddVertices(std::span<const float> positions, std::span<const float> normals) {
  VOXSTORE_RETURN_IF_ERROR(CheckVertexArrays(positions, normals));
  vertices_ += positions.size() / 3;
  return Status::Ok();
}

Status CountingMeshSink::AddTriangles(std::span<const uint32_t> indices) {
  VOXSTORE_RETURN_IF_ERROR(CheckTriangleArray(indices));
  triangles_ += indices.size() / 3;
  return Status::Ok();
}

Status CountingMeshSink::Finish() {
  finished_ = true;
  return Status::Ok();
}

Status MemoryMeshSink::AddVertices(std::span<const float> positions, std::span<const float> normals) {
  VOXSTORE_RETURN_IF_ERROR(CheckVertexArrays(positions, normals));
  if (!mesh_.positions.empty() && normals.empty() != mesh_.normals.empty()) {
    return Status::InvalidArgument("mesh normals: given for some vertices only; expected all or none");
  }
  mesh_.positions.insert(mesh_.positions.end(), positions.begin(), positions.end());
  mesh_.normals.insert(mesh_.normals.end(), normals.begin(), normals.end());
  return Status::Ok();
}

Status MemoryMeshSink::AddTriangles(std::span<const uint32_t> indices) {
  VOXSTORE_RETURN_IF_ERROR(CheckTriangleArray(indices));
  const uint64_t vertices = mesh_.vertex_count();
  for (uint32_t index : indices) {
    if (index >= vertices) {
      return Status::InvalidArgument("mesh triangle: vertex " + std::to_string(index) + " not appended yet (" +
                                     std::to_string(vertices) + " vertices so far)");
    }
  }
  mesh_.triangles.insert(mesh_.triangles.end(), indices.begin(), indices.end());
  return Status::Ok();
}

Status MemoryMeshSink::Finish() {
  finished_ = true;
  return Status::Ok();
}

}  // namespace voxstore
