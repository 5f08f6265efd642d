// Isosurface queries: the mesh of (time step, λ) from a Step (voxstore/store.h), read with long
// sequential reads from the span-space layout and triangulated on every core (dissertation §4.3).
//
//   voxstore::CountingMeshSink counts;
//   voxstore::QueryStats stats;
//   voxstore::Status s = voxstore::QueryIsosurface(*step, 128.0, {}, &counts, &stats);
//
// Conventions (DESIGN.md): a vertex is inside when value >= λ; a cell is active when
// vmin < λ <= vmax, as vtkFlyingEdges3D; the mesh is in voxel space, one vertex per intersected
// grid edge, shared between the triangles that use it, and the same for any thread count.
// Errors: an isovalue outside the sample type's range or not finite is kInvalidArgument; a damaged
// chunk kCorruption naming the file; a sink's failure is returned as it is. On failure the sink
// is not finished, so a file sink leaves no partial mesh behind.
// Thread safety: any number of queries may run at once on one Step, each with its own sink.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "voxstore/progress.h"
#include "voxstore/scalar_type.h"
#include "voxstore/status.h"
#include "voxstore/store.h"

namespace voxstore {

// An indexed triangle mesh held in memory (voxel-space vertices). Plain value type.
struct Mesh {
  std::vector<float> positions;     // x, y, z per vertex
  std::vector<float> normals;       // nx, ny, nz per vertex, or empty when the mesh has none
  std::vector<uint32_t> triangles;  // three vertex indices per triangle

  size_t vertex_count() const { return positions.size() / 3; }
  size_t triangle_count() const { return triangles.size() / 3; }
  bool has_normals() const { return !normals.empty(); }
};

// Where a query streams its mesh, piece by piece. A producer appends vertices and triangles in any
// interleaving, with one rule: a triangle only names vertices appended before it (vertex i is the
// i-th vertex appended overall). Finish() is called once, after the last piece, and only when the
// whole mesh was produced; a sink destroyed without Finish() must leave no result behind (the
// library's mesh file writers — PLY, STL, OBJ, glb — remove their temporary files).
// A sink is called by one thread at a time.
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

// A sink that writes the mesh to the file `path` on `fs` (null = DefaultFileSystem()), its format
// chosen by the extension, case-insensitive: .stl binary STL, .obj Wavefront OBJ, .glb binary glTF,
// anything else binary little-endian PLY (with normals when `normals`). It streams through spool
// files beside `path` (a mesh may exceed memory) and publishes `path` atomically in Finish(); a
// sink destroyed without Finish() removes everything it wrote. `fs` must outlive the sink.
Result<std::unique_ptr<MeshSink>> OpenMeshFile(const std::string& path, bool normals, FileSystem* fs = nullptr);

// A sink that forwards to `inner` (not owned; it must outlive this one) a mesh in world units:
// each vertex p becomes A · (p, 1) for the 3 × 4 row-major affine `voxel_to_world`
// (VoxelToWorld(step.info()), voxstore/volume_info.h), each normal n the normalised A⁻ᵀ n, and
// where A mirrors (det < 0) each triangle's winding is reversed so the faces keep their side.
// kInvalidArgument when A is singular.
Result<std::unique_ptr<MeshSink>> NewWorldUnitsMeshSink(MeshSink* inner, const std::array<double, 12>& voxel_to_world);

struct QueryOptions {
  bool normals = false;                  // per-vertex normals from the gradient
  int threads = 0;                       // triangulation threads; 0 = all hardware threads
  // Memory the query may use: the brick reads' buffers (96 MiB) first, then half the rest for the
  // records in flight and half for the mesh merger. Below 128 MiB the query fails with
  // kInvalidArgument naming the least workable budget. A MemoryMeshSink's mesh comes on top.
  uint64_t memory_budget = uint64_t{1} << 30;
  size_t batch_bytes = size_t{4} << 20;  // at most this many record bytes handed to the triangulation at once
  int queue_batches = 4;                 // batches in flight between reads and triangulation
  bool triangulate = true;               // false: retrieve the active records only (I/O benchmarks)
  // Told the active metacells the index lists (an upper bound where a range ends at the first
  // record below λ) and each one read; when it cancels, the query stops at its next read and
  // returns kCancelled without finishing the sink. May be null; used by one query at a time.
  Progress* progress = nullptr;
};

// The figures of one query (`query --stats`, DESIGN.md).
struct QueryStats {
  uint64_t active_metacells = 0;
  uint64_t ranges = 0;            // brick ranges the index returned
  uint64_t bytes_read = 0;        // bytes requested from the brick files
  uint64_t active_bytes = 0;      // active_metacells × record bytes (what an ideal read would fetch)
  uint64_t requests = 0;          // read requests issued
  uint64_t triangles = 0, vertices = 0;
  int64_t active_cells = 0;
  double retrieval_seconds = 0;      // index walk + reads + checksums + decompression
  double triangulation_seconds = 0;  // triangulation time outside the sink
  double output_seconds = 0;         // time inside the sink (writing the mesh)
  double total_seconds = 0;          // wall time of the whole query
};


// The isosurface λ of `step` into `sink`, finished on success (with triangulate == false the sink
// gets nothing and is not finished). A partitioned store's partitions are queried in turn into the
// one sink; vertices on the faces between two partitions' metacells then appear once per partition.
// `stats` (may be null) receives this call's figures.
Status QueryIsosurface(const Step& step, double iso, const QueryOptions& options, MeshSink* sink,
                       QueryStats* stats = nullptr);

}  // namespace voxstore
