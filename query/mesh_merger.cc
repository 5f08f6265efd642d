#include "query/mesh_merger.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

namespace voxstore::query {

Status MeshMerger::Merge(const BatchMesh& batch) {
  const size_t count = batch.vertex_count();
  const bool normals = !batch.normals.empty();
  remap_.assign(count, kNew);
  positions_.resize(3 * count);  // at most every vertex is new; cut to the new ones below
  normals_.resize(normals ? 3 * count : 0);
  uint64_t next = vertices_;
  size_t taken = 0;
  auto take = [&](uint32_t v) {  // batch vertex v is new to the mesh: the next number
    remap_[v] = static_cast<uint32_t>(next++);
    std::memcpy(positions_.data() + 3 * taken, batch.positions.data() + 3 * v, 3 * sizeof(float));
    if (normals) std::memcpy(normals_.data() + 3 * taken, batch.normals.data() + 3 * v, 3 * sizeof(float));
    ++taken;
  };
  // Shared vertices first, in batch order: an edge already produced (by an earlier batch or
  // earlier in this one) maps to its vertex; a new edge is numbered now and waits for the others.
  constexpr size_t kPrefetchAhead = 8;  // the map is large and probed at random: hide the misses
  for (size_t i = 0; i < std::min(kPrefetchAhead, batch.shared.size()); ++i)
    open_.Prefetch(batch.shared[i].edge);
  for (size_t i = 0; i < batch.shared.size(); ++i) {
    if (i + kPrefetchAhead < batch.shared.size()) open_.Prefetch(batch.shared[i + kPrefetchAhead].edge);
    const BatchMesh::SharedVertex& shared = batch.shared[i];
    auto [open, inserted] = open_.Insert(
        shared.edge, OpenVertex{static_cast<uint32_t>(next), static_cast<uint32_t>(shared.sharers - 1)});
    if (inserted) {
      take(shared.vertex);
    } else {
      remap_[shared.vertex] = open->index;
      if (--open->remaining == 0) open_.Erase(shared.edge);
    }
  }
  for (uint32_t v = 0; v < count; ++v) {
    if (remap_[v] == kNew) take(v);
  }
  if (next > kMaxVertices) {
    return Status::Unsupported("isosurface: more than " + std::to_string(kMaxVertices) + " vertices");
  }
  vertices_ = next;
  positions_.resize(3 * taken);
  normals_.resize(normals ? 3 * taken : 0);
  triangles_out_.resize(batch.triangles.size());
  for (size_t i = 0; i < batch.triangles.size(); ++i) {
    triangles_out_[i] = remap_[batch.triangles[i]];
  }
  const auto start = std::chrono::steady_clock::now();
  if (!positions_.empty()) VOXSTORE_RETURN_IF_ERROR(sink_->AddVertices(positions_, normals_));
  if (!triangles_out_.empty()) VOXSTORE_RETURN_IF_ERROR(sink_->AddTriangles(triangles_out_));
  sink_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  triangles_ += batch.triangles.size() / 3;
  metacells_ += batch.metacells;
  active_cells_ += batch.active_cells;
  return Status::Ok();
}

}  // namespace voxstore::query
