#include "query/mesh_merger.h"

#include <chrono>
#include <string>

namespace voxstore::query {

Status MeshMerger::Merge(const BatchMesh& batch) {
  const size_t count = batch.vertex_count();
  remap_.assign(count, -1);
  for (const BatchMesh::SharedVertex& shared : batch.shared) {
    auto it = open_.find(shared.edge);
    if (it == open_.end()) continue;
    remap_[shared.vertex] = it->second.index;
    if (it->second.remaining <= shared.sightings) {
      open_.erase(it);
    } else {
      it->second.remaining -= shared.sightings;
    }
  }
  positions_.clear();
  normals_.clear();
  const bool normals = !batch.normals.empty();
  const int64_t first_new = static_cast<int64_t>(vertices_);
  for (size_t v = 0; v < count; ++v) {
    if (remap_[v] >= 0) continue;
    if (vertices_ >= kMaxVertices) {
      return Status::Unsupported("isosurface: more than " + std::to_string(kMaxVertices) + " vertices");
    }
    remap_[v] = static_cast<int64_t>(vertices_++);
    positions_.insert(positions_.end(), batch.positions.begin() + 3 * v, batch.positions.begin() + 3 * v + 3);
    if (normals) normals_.insert(normals_.end(), batch.normals.begin() + 3 * v, batch.normals.begin() + 3 * v + 3);
  }
  for (const BatchMesh::SharedVertex& shared : batch.shared) {  // new here: wait for the others
    const int64_t index = remap_[shared.vertex];
    if (index >= first_new && shared.sightings < shared.sharers) {
      open_.emplace(shared.edge, OpenVertex{static_cast<uint32_t>(index),
                                            static_cast<uint32_t>(shared.sharers - shared.sightings)});
    }
  }
  triangles_out_.resize(batch.triangles.size());
  for (size_t i = 0; i < batch.triangles.size(); ++i) {
    triangles_out_[i] = static_cast<uint32_t>(remap_[batch.triangles[i]]);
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
