// MeshMerger: turns a sequence of BatchMeshes into one mesh with shared vertices, streamed to a
// MeshSink. A shared vertex (one on a plane between metacells, query/metacell_triangulator.h)
// whose edge an earlier batch, or an earlier metacell of the same batch, produced is mapped to
// that vertex's number through a hash map keyed by its global edge id; the batch's other
// vertices get new global numbers, its new shared vertices first, in batch order.
//
// Memory: the map holds the shared vertices that not every metacell containing their edge has
// produced yet (a flat hash map, query/edge_map.h). An intersected edge makes every cell around it active, so
// when the records of all active metacells are merged, an entry leaves the map as soon as its last metacell
// is merged: the map holds O(face vertices) and, for spatially coherent input, much less. Merging only some
// of the active records stays correct but leaves entries behind.
// REQUIRES: every metacell is merged at most once (distinct record ids).
// Ownership: borrows the sink. Thread safety: Merge() calls must be serialised by the caller.
#pragma once

#include <cstdint>
#include <vector>

#include "query/default_init_vector.h"
#include "query/edge_map.h"
#include "voxstore/query.h"
#include "query/metacell_triangulator.h"
#include "voxstore/status.h"

namespace voxstore::query {

class MeshMerger {
 public:
  // Vertex indices are uint32: at most this many vertices in one mesh.
  static constexpr uint64_t kMaxVertices = 4294967295u;

  explicit MeshMerger(MeshSink* sink) : sink_(sink) {}

  // Appends the batch's new vertices, then its triangles, to the sink.
  Status Merge(const BatchMesh& batch);

  uint64_t vertices() const { return vertices_; }
  uint64_t triangles() const { return triangles_; }
  int64_t metacells() const { return metacells_; }
  int64_t active_cells() const { return active_cells_; }
  // Shared vertices still waiting for another metacell.
  size_t open_shared_vertices() const { return open_.size(); }
  // Seconds spent inside sink calls.
  double sink_seconds() const { return sink_seconds_; }

 private:
  struct OpenVertex {
    uint32_t index;      // global vertex number
    uint32_t remaining;  // metacells that have not produced it yet
  };
  MeshSink* sink_;
  EdgeMap<OpenVertex> open_;
  static constexpr uint32_t kNew = ~uint32_t{0};
  std::vector<uint32_t> remap_;  // batch vertex → global number, or kNew while unnumbered
  DefaultInitVector<float> positions_, normals_;  // the batch's new vertices
  DefaultInitVector<uint32_t> triangles_out_;
  uint64_t vertices_ = 0, triangles_ = 0;
  int64_t metacells_ = 0, active_cells_ = 0;
  double sink_seconds_ = 0;
};

}  // namespace voxstore::query
