// MeshSink: where an isosurface extraction streams its mesh, piece by piece.
//
// A producer appends vertices and triangles in any interleaving, with one rule: a triangle only
// names vertices appended before it. Vertex i is the i-th vertex appended overall. Finish() is
// called once, after the last piece, and only when the whole mesh was produced; a sink destroyed
// without Finish() must leave no result behind (the file writers remove their temporary files).
// Implementations: CountingMeshSink (for --count-only), MemoryMeshSink (collects a Mesh), the mesh
// file writers (PLY, STL, OBJ, glb: query/mesh_writer.h).
// Thread safety: a sink is called by one thread at a time (producers serialise their calls).
#pragma once

#include <cstdint>
#include <span>
#include <utility>

#include "query/mesh.h"
#include "voxstore/status.h"

namespace voxstore::query {

class MeshSink {
 public:
  virtual ~MeshSink() = default;
  // Appends positions.size() / 3 vertices. `normals` is empty, or holds one normal per vertex.
  virtual Status AddVertices(std::span<const float> positions, std::span<const float> normals) = 0;
  // Appends indices.size() / 3 triangles (counter-clockwise seen from the lower-valued side).
  virtual Status AddTriangles(std::span<const uint32_t> indices) = 0;
  // Completes the mesh (a file sink publishes it here).
  virtual Status Finish() = 0;
};

// Counts what it is given and keeps nothing.
class CountingMeshSink final : public MeshSink {
 public:
  Status AddVertices(std::span<const float> positions, std::span<const float> normals) override;
  Status AddTriangles(std::span<const uint32_t> indices) override;
  Status Finish() override;

  uint64_t vertices() const { return vertices_; }
  uint64_t triangles() const { return triangles_; }
  bool finished() const { return finished_; }

 private:
  uint64_t vertices_ = 0, triangles_ = 0;
  bool finished_ = false;
};

// Collects the mesh in memory; checks that every triangle names a vertex already appended.
class MemoryMeshSink final : public MeshSink {
 public:
  Status AddVertices(std::span<const float> positions, std::span<const float> normals) override;
  Status AddTriangles(std::span<const uint32_t> indices) override;
  Status Finish() override;

  const Mesh& mesh() const { return mesh_; }
  Mesh TakeMesh() { return std::move(mesh_); }
  bool finished() const { return finished_; }

 private:
  Mesh mesh_;
  bool finished_ = false;
};

}  // namespace voxstore::query
