#include "query/metacell_triangulator.h"

#include <cmath>
#include <string>

#include "storage/metacell/metacell_record.h"

namespace voxstore::query {

template <typename T>
MetacellTriangulator<T>::MetacellTriangulator(const MetacellGrid& grid, double iso, bool normals)
    : grid_(grid), iso_(iso), normals_(normals), side_(grid.side()), table_(GetMarchingCubesTable()) {
  const uint32_t s = static_cast<uint32_t>(side_);
  stride_ = {1, s, s * s};
  for (int c = 0; c < 8; ++c) {
    corner_offset_[c] = kCubeCorners[c][0] * stride_[0] + kCubeCorners[c][1] * stride_[1] +
                        kCubeCorners[c][2] * stride_[2];
  }
  for (int e = 0; e < 12; ++e) {
    edge_slot_offset_[e] = 3 * corner_offset_[kCubeEdges[e][0]] + static_cast<uint32_t>(kCubeEdgeAxis[e]);
  }
  values_.resize(grid.ValueCount());
  inside_.resize(grid.ValueCount());
  slot_vertex_.assign(3 * grid.ValueCount(), -1);
}

template <typename T>
Status MetacellTriangulator<T>::Add(const char* record) {
  const uint32_t id = RecordId(record);
  if (id >= grid_.total()) {
    return Status::Corruption("metacell record id " + std::to_string(id) + ": expected an id below " +
                              std::to_string(grid_.total()));
  }
  origin_ = grid_.Origin(id);
  extent_ = grid_.CellExtent(id);
  LoadRecord(record);
  ClassifyCells();
  EmitVertices();
  EmitTriangles();
  for (uint32_t slot : used_slots_) slot_vertex_[slot] = -1;
  used_slots_.clear();
  ++batch_.metacells;
  batch_.active_cells += static_cast<int64_t>(active_.size());
  return Status::Ok();
}

template <typename T>
BatchMesh MetacellTriangulator<T>::TakeBatch() {
  BatchMesh batch = std::move(batch_);
  batch_ = BatchMesh();
  shared_index_.clear();
  return batch;
}

// Stage 1: the record's samples and their inside flags (value >= λ).
template <typename T>
void MetacellTriangulator<T>::LoadRecord(const char* record) {
  RecordValues<T>(record, values_.size(), values_.data());
  for (size_t i = 0; i < values_.size(); ++i) inside_[i] = static_cast<double>(values_[i]) >= iso_;
}

// Stage 2: the cube case of every real cell; keeps the active ones (case neither 0 nor 255).
template <typename T>
void MetacellTriangulator<T>::ClassifyCells() {
  active_.clear();
  for (int k = 0; k < extent_[2]; ++k) {
    for (int j = 0; j < extent_[1]; ++j) {
      const uint32_t row = stride_[1] * static_cast<uint32_t>(j) + stride_[2] * static_cast<uint32_t>(k);
      for (int i = 0; i < extent_[0]; ++i) {
        const uint32_t v = row + static_cast<uint32_t>(i);
        int cube_case = 0;
        for (int c = 0; c < 8; ++c) cube_case |= inside_[v + corner_offset_[c]] << c;
        if (cube_case != 0 && cube_case != 255) active_.push_back({v, static_cast<uint8_t>(cube_case)});
      }
    }
  }
}

// Stage 3: one vertex per intersected edge of the active cells.
template <typename T>
void MetacellTriangulator<T>::EmitVertices() {
  for (const ActiveCell& cell : active_) {
    const CubeCase& cube = table_[cell.cube_case];
    for (int t = 0; t < cube.count; ++t) {
      for (uint8_t e : cube.triangles[t]) {
        const uint32_t slot = 3 * cell.vertex + edge_slot_offset_[e];
        if (slot_vertex_[slot] >= 0) continue;
        slot_vertex_[slot] = static_cast<int32_t>(EmitVertex(slot));
        used_slots_.push_back(slot);
      }
    }
  }
}

// Stage 4: the triangles of the active cells, in batch vertex numbers.
template <typename T>
void MetacellTriangulator<T>::EmitTriangles() {
  for (const ActiveCell& cell : active_) {
    const CubeCase& cube = table_[cell.cube_case];
    for (int t = 0; t < cube.count; ++t) {
      for (uint8_t e : cube.triangles[t]) {
        batch_.triangles.push_back(static_cast<uint32_t>(slot_vertex_[3 * cell.vertex + edge_slot_offset_[e]]));
      }
    }
  }
}

template <typename T>
std::array<int, 3> MetacellTriangulator<T>::LocalCoords(uint32_t vertex) const {
  const int s = side_;
  const int v = static_cast<int>(vertex);
  return {v % s, (v / s) % s, v / (s * s)};
}

// Returns the batch vertex of local edge `slot`, creating it (and its shared entry) as needed.
template <typename T>
uint32_t MetacellTriangulator<T>::EmitVertex(uint32_t slot) {
  const uint32_t lower = slot / 3;
  const int axis = static_cast<int>(slot % 3);
  const std::array<int, 3> local = LocalCoords(lower);
  const Dims& dims = grid_.dims();
  const std::array<int64_t, 3> n = {dims.x, dims.y, dims.z};
  std::array<int64_t, 3> global;
  int shared_planes = 0;
  for (int b = 0; b < 3; ++b) {
    global[b] = origin_[b] + local[b];
    if (b != axis && global[b] % grid_.m() == 0 && global[b] > 0 && global[b] < n[b] - 1) ++shared_planes;
  }
  const uint64_t edge = 3 * static_cast<uint64_t>(global[0] + n[0] * (global[1] + n[1] * global[2])) +
                        static_cast<uint64_t>(axis);
  if (shared_planes > 0) {
    auto [it, inserted] = shared_index_.try_emplace(edge, static_cast<uint32_t>(batch_.shared.size()));
    if (!inserted) {
      BatchMesh::SharedVertex& shared = batch_.shared[it->second];
      ++shared.sightings;
      return shared.vertex;
    }
    batch_.shared.push_back({edge, static_cast<uint32_t>(batch_.vertex_count()),
                             static_cast<uint8_t>(1 << shared_planes), 1});
  }
  const uint32_t upper = lower + stride_[axis];
  const double t = EdgeCrossing(static_cast<double>(values_[lower]), static_cast<double>(values_[upper]), iso_);
  for (int b = 0; b < 3; ++b) {
    batch_.positions.push_back(static_cast<float>(static_cast<double>(global[b]) + (b == axis ? t : 0.0)));
  }
  if (normals_) {
    std::array<int, 3> upper_local = local;
    ++upper_local[axis];
    const std::array<double, 3> g0 = Gradient(lower, local), g1 = Gradient(upper, upper_local);
    std::array<double, 3> g;
    for (int b = 0; b < 3; ++b) g[b] = g0[b] + t * (g1[b] - g0[b]);
    const double length = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int b = 0; b < 3; ++b) batch_.normals.push_back(length > 0 ? static_cast<float>(-g[b] / length) : 0.0f);
  }
  return static_cast<uint32_t>(batch_.vertex_count() - 1);
}

// Central differences where both neighbours are real vertices of the record, else one-sided.
template <typename T>
std::array<double, 3> MetacellTriangulator<T>::Gradient(uint32_t vertex, const std::array<int, 3>& local) const {
  std::array<double, 3> g;
  for (int b = 0; b < 3; ++b) {
    const bool has_lower = local[b] > 0, has_upper = local[b] < extent_[b];
    const double lo = static_cast<double>(values_[has_lower ? vertex - stride_[b] : vertex]);
    const double hi = static_cast<double>(values_[has_upper ? vertex + stride_[b] : vertex]);
    g[b] = (hi - lo) / ((has_lower && has_upper) ? 2.0 : 1.0);
  }
  return g;
}

template class MetacellTriangulator<uint8_t>;
template class MetacellTriangulator<uint16_t>;
template class MetacellTriangulator<int16_t>;
template class MetacellTriangulator<float>;

}  // namespace voxstore::query
