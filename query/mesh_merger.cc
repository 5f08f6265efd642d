#include "query/mesh_merger.h"

#include <algorithm>
#include <chrono>
#include <string>

namespace voxstore::query {

Status MeshMerger::Merge(const BatchMesh& batch) {
  const size_t count = batch.vertex_count();
  remap_.assign(count, -1);
  for (const BatchMesh::SharedVertex& shared : batch.shared) {
    OpenVertex* open = open_.Find(shared.edge);
    if (open == nullptr) continue;
    remap_[shared.vertex] = open->index;
    if (open->remaining <= shared.sightings) {
      open_.Erase(shared.edge);
    } else {
      open->remaining -= shared.sightings;
    }
  }
  const bool normals = !batch.normals.empty();
  const int64_t first_new = static_cast<int64_t>(vertices_);
  size_t fresh = count;  // batch vertices that are new to the mesh
  for (size_t v = 0; v < count; ++v) fresh -= remap_[v] >= 0;
  if (vertices_ + fresh > kMaxVertices) {
    return Status::Unsupported("isosurface: more than " + std::to_string(kMaxVertices) + " vertices");
  }
  positions_.resize(3 * fresh);
  normals_.resize(normals ? 3 * fresh : 0);
  float* position = positions_.data();
  float* normal = normals_.data();
  for (size_t v = 0; v < count; ++v) {
    if (remap_[v] >= 0) continue;
    remap_[v] = static_cast<int64_t>(vertices_++);
    std::copy_n(batch.positions.data() + 3 * v, 3, position);
    position += 3;
    if (normals) {
      std::copy_n(batch.normals.data() + 3 * v, 3, normal);
      normal += 3;
    }
  }
  for (const BatchMesh::SharedVertex& shared : batch.shared) {  // new here: wait for the others
    const int64_t index = remap_[shared.vertex];
    if (index >= first_new && shared.sightings < shared.sharers) {
      open_.Insert(shared.edge, OpenVertex{static_cast<uint32_t>(index),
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
