// MetacellTriangulator: marching cubes over the active cells of metacell records
// (storage/metacell/metacell_grid.h), producing a BatchMesh whose vertices are numbered within
// the batch. IsosurfaceExtractor (query/isosurface.h) runs one per work item on every core and
// merges the batches into one shared-vertex mesh with MeshMerger (query/mesh_merger.h).
//
// Vertex identity: one vertex per intersected grid edge. The global id of an edge is
//   3 · (x + nx · (y + ny · z)) + axis,   (x, y, z) its lower vertex, axis 0/1/2 = x/y/z.
// Only edges on a plane between two metacells (a coordinate other than the edge's axis is a
// multiple of m strictly inside the volume) can belong to several metacells; such a vertex is
// "shared" and carries its edge id (and how many metacells contain it, 2 or 4) so the merger can
// deduplicate it. Every other vertex is numbered locally, without any lookup. The triangulator
// does no lookup at all: two metacells of one batch that share an edge each produce its vertex,
// and the merger's one hash probe per shared vertex (query/edge_map.h) deduplicates them as it
// does across batches. Memory is O(vertices of the batch) here and O(face vertices) in the merger.
// Stages (LoadRecord → ClassifyCells → CountVertices → EmitVertices → EmitTriangles), flying-edges
// style: the inside flags of each x-row of vertices are packed into a bit mask; intersected edges
// are the set bits of row XORs (x: a row against itself shifted, y and z: against the
// neighbouring row), so vertices are made per intersected edge without visiting the others, and
// cell rows whose four bounding vertex rows are all inside or all outside are skipped. Vertices
// and triangles are counted first and written into buffers sized once per record.
// Vertices of a record are numbered x-edges first, then y, then z, each in row order.
// Positions: linear interpolation on the edge in voxel space (EdgeCrossing in
// query/marching_cubes.h). Normals (optional): −gradient, normalised, interpolated along the edge
// from the gradients at its two vertices; gradients are central differences, one-sided where the
// neighbour lies outside the record's real vertices (metacell faces and the volume's border), as
// a record holds no samples beyond its one-vertex overlap. A vertex where the gradient vanishes
// gets the normal (0, 0, 0).
// Only cells inside the record's CellExtent() are triangulated; the record's vmin/vmax header is
// not consulted, so inactive records are allowed (they add nothing).
// Thread safety: one triangulator per thread; it owns its scratch buffers and its batch.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "query/default_init_vector.h"
#include "query/marching_cubes.h"
#include "voxstore/status.h"
#include "storage/metacell/metacell_grid.h"

namespace voxstore::query {

// The triangles of a batch of metacells, indexing the batch's own vertices.
struct BatchMesh {
  // A vertex on a plane between metacells, which other batches may produce too.
  struct SharedVertex {
    uint64_t edge = 0;    // global edge id
    uint32_t vertex = 0;  // index into this batch's vertices
    uint8_t sharers = 0;  // metacells that contain the edge (2 or 4)
  };
  DefaultInitVector<float> positions;     // x, y, z per vertex (voxel space)
  DefaultInitVector<float> normals;       // nx, ny, nz per vertex when normals were asked for
  DefaultInitVector<uint32_t> triangles;  // batch vertex indices, three per triangle
  std::vector<SharedVertex> shared;       // one per shared vertex produced, in order of creation
  int64_t metacells = 0;
  int64_t active_cells = 0;

  size_t vertex_count() const { return positions.size() / 3; }
};

template <typename T>
class MetacellTriangulator {
 public:
  // REQUIRES: `grid` valid (MetacellGrid::Validate); `iso` not NaN.
  MetacellTriangulator(const MetacellGrid& grid, double iso, bool normals);

  // Triangulates the active cells of one record (grid.RecordBytes(type of T) bytes at `record`,
  // read through storage/metacell/metacell_record.h) into the current batch. Fails when the
  // record's id lies outside the grid.
  Status Add(const char* record);
  // Returns the batch built so far and starts an empty one.
  BatchMesh TakeBatch();

 private:
  struct ActiveCell {
    uint32_t vertex;  // local index of the cell's lowest vertex
    uint8_t cube_case;
  };
  // The named stages of one metacell.
  void LoadRecord(const char* record);
  void ClassifyCells();
  void CountVertices();
  void EmitVertices();
  void EmitTriangles();
  // Writes batch vertex `vertex`: the crossing on the edge from local vertex `lower` (coordinates
  // `local`) along kAxis, lying on `planes` planes between metacells; records it in slot_vertex_.
  template <int kAxis>
  void EmitVertex(uint32_t vertex, uint32_t lower, const std::array<int, 3>& local, int planes);
  // Writes the normal of batch vertex `vertex`, at parameter t on the edge from `lower` to `upper`.
  void EmitNormal(uint32_t vertex, uint32_t lower, uint32_t upper, int axis, const std::array<int, 3>& local,
                  double t);
  std::array<double, 3> Gradient(uint32_t vertex, const std::array<int, 3>& local) const;

  MetacellGrid grid_;
  double iso_;
  bool normals_;
  int side_;
  std::array<int64_t, 3> dims_;
  std::array<uint32_t, 3> stride_;             // local index step along x, y, z
  std::array<uint32_t, 12> edge_slot_offset_;  // slot of edge e relative to 3 × the cell's index
  const MarchingCubesTable& table_;

  // The metacell being triangulated.
  std::array<int64_t, 3> origin_{};
  std::array<int, 3> extent_{};
  std::array<std::array<uint8_t, 17>, 3> on_plane_{};   // [axis][local]: lies on a plane between metacells
  std::array<std::array<double, 17>, 3> coordinate_{};  // [axis][local]: the global coordinate
  std::vector<T> values_;             // the record's samples, then padding that row compares may read
  std::vector<uint32_t> row_inside_;  // bit i of row j + side·k: vertex (i, j, k) is inside
  // A vertex row's intersected edges along one axis: bit i set for the edge from vertex (i, j, k).
  struct CrossedRow {
    uint32_t crossed;
    uint8_t axis, j, k;
  };
  std::vector<ActiveCell> active_;
  uint32_t triangle_count_ = 0;  // of the active cells
  std::vector<CrossedRow> crossed_;
  uint32_t vertex_count_ = 0;  // intersected edges
  // Batch vertex of local edge slot 3·vertex + axis; valid for the intersected edges of the
  // current metacell (EmitVertices writes all of them before EmitTriangles reads any).
  std::vector<uint32_t> slot_vertex_;

  BatchMesh batch_;
};

extern template class MetacellTriangulator<uint8_t>;
extern template class MetacellTriangulator<uint16_t>;
extern template class MetacellTriangulator<int16_t>;
extern template class MetacellTriangulator<float>;

}  // namespace voxstore::query
