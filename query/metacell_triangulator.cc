#include "query/metacell_triangulator.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "storage/metacell/metacell_record.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace voxstore::query {

namespace {

// Swaps the two bits of a corner pair: vertex rows at y + 1 hold corners 3, 2 (x, x + 1) and
// 7, 6, in the opposite order of corners 0, 1 and 4, 5 in the rows at y.
constexpr std::array<uint32_t, 4> kSwapPair = {0, 2, 1, 3};

uint32_t LowBits(int n) { return (uint32_t{1} << n) - 1; }

// Set bits of a row mask (at most 17 bits) by table: the baseline x86-64 target has no popcnt
// instruction, and std::popcount then becomes a library call.
constexpr std::array<uint8_t, 256> kByteBits = [] {
  std::array<uint8_t, 256> bits{};
  for (int b = 1; b < 256; ++b) bits[b] = static_cast<uint8_t>((b & 1) + bits[b / 2]);
  return bits;
}();
uint32_t RowBits(uint32_t mask) {
  return kByteBits[mask & 255] + kByteBits[(mask >> 8) & 255] + kByteBits[mask >> 16];
}

// Values read past a record's last row by InsideMask16 (the scratch buffer is padded by this).
constexpr size_t kRowPad = 16;

#if defined(__SSE2__)
// Bit i set when row[i] >= threshold, for i < 16, sixteen compares at once; reads row[0..15].
inline uint32_t InsideMask16(const uint8_t* row, uint8_t threshold) {
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row));
  const __m128i inside = _mm_cmpeq_epi8(_mm_max_epu8(v, _mm_set1_epi8(static_cast<char>(threshold))), v);
  return static_cast<uint32_t>(_mm_movemask_epi8(inside));
}
// 16-bit samples as signed lanes: unsigned ones with the sign bit flipped (order-preserving).
template <typename T>
uint32_t InsideMask16Of16Bit(const T* row, T threshold, uint16_t flip) {
  const __m128i bias = _mm_set1_epi16(static_cast<short>(flip));
  const __m128i t = _mm_set1_epi16(static_cast<short>(static_cast<uint16_t>(threshold) ^ flip));
  const __m128i lo = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row)), bias);
  const __m128i hi = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 8)), bias);
  const __m128i outside = _mm_packs_epi16(_mm_cmpgt_epi16(t, lo), _mm_cmpgt_epi16(t, hi));
  return ~static_cast<uint32_t>(_mm_movemask_epi8(outside)) & 0xFFFFu;
}
inline uint32_t InsideMask16(const uint16_t* row, uint16_t threshold) {
  return InsideMask16Of16Bit(row, threshold, 0x8000);
}
inline uint32_t InsideMask16(const int16_t* row, int16_t threshold) {
  return InsideMask16Of16Bit(row, threshold, 0);
}
#endif

// Bit i set when row[i] >= threshold, for i < n (n <= 17); may read row[0..15] whatever n is.
template <typename T, typename Threshold>
uint32_t InsideMask(const T* row, int n, Threshold threshold) {
#if defined(__SSE2__)
  if constexpr (std::is_integral_v<T> && sizeof(T) <= 2) {
    uint32_t mask = InsideMask16(row, threshold);
    if (n > 16) mask |= static_cast<uint32_t>(row[16] >= threshold) << 16;
    return mask & LowBits(n);
  }
#endif
  uint32_t mask = 0;
  for (int i = 0; i < n; ++i) mask |= static_cast<uint32_t>(row[i] >= threshold) << i;
  return mask;
}

}  // namespace

template <typename T>
MetacellTriangulator<T>::MetacellTriangulator(const MetacellGrid& grid, double iso, bool normals)
    : grid_(grid),
      iso_(iso),
      normals_(normals),
      side_(grid.side()),
      dims_({grid.dims().x, grid.dims().y, grid.dims().z}),
      table_(GetMarchingCubesTable()) {
  const uint32_t s = static_cast<uint32_t>(side_);
  stride_ = {1, s, s * s};
  for (int e = 0; e < 12; ++e) {
    const auto& corner = kCubeCorners[kCubeEdges[e][0]];
    const uint32_t offset = corner[0] * stride_[0] + corner[1] * stride_[1] + corner[2] * stride_[2];
    edge_slot_offset_[e] = 3 * offset + static_cast<uint32_t>(kCubeEdgeAxis[e]);
  }
  values_.resize(grid.ValueCount() + kRowPad);
  row_inside_.resize(s * s);
  slot_vertex_.resize(3 * grid.ValueCount());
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
  const int64_t m = grid_.m();
  for (int b = 0; b < 3; ++b) {
    for (int l = 0; l <= extent_[b]; ++l) {
      const int64_t g = origin_[b] + l;
      on_plane_[b][l] = g % m == 0 && g > 0 && g < dims_[b] - 1;
      coordinate_[b][l] = static_cast<double>(g);
    }
  }
  LoadRecord(record);
  ClassifyCells();
  CountVertices();
  EmitVertices();
  EmitTriangles();
  ++batch_.metacells;
  batch_.active_cells += static_cast<int64_t>(active_.size());
  return Status::Ok();
}

template <typename T>
BatchMesh MetacellTriangulator<T>::TakeBatch() {
  BatchMesh batch = std::move(batch_);
  batch_ = BatchMesh();
  // The next batch is likely of similar size: spare its buffers the regrowth.
  batch_.positions.reserve(batch.positions.size());
  batch_.normals.reserve(batch.normals.size());
  batch_.triangles.reserve(batch.triangles.size());
  batch_.shared.reserve(batch.shared.size());
  return batch;
}

// Stage 1: the record's samples and, per x-row of real vertices, the bit mask of inside flags
// (value >= λ; for integer samples, value >= ⌈λ⌉, compared in the sample type).
template <typename T>
void MetacellTriangulator<T>::LoadRecord(const char* record) {
  RecordValues<T>(record, values_.size() - kRowPad, values_.data());
  auto fill = [&](auto threshold) {
    for (int k = 0; k <= extent_[2]; ++k) {
      for (int j = 0; j <= extent_[1]; ++j) {
        row_inside_[j + side_ * k] =
            InsideMask(values_.data() + stride_[1] * j + stride_[2] * k, extent_[0] + 1, threshold);
      }
    }
  };
  if constexpr (std::is_integral_v<T>) {
    const double ceiling = std::ceil(iso_);
    if (ceiling > static_cast<double>(std::numeric_limits<T>::max())) {
      std::fill(row_inside_.begin(), row_inside_.end(), 0u);
    } else {
      fill(static_cast<T>(std::max(ceiling, static_cast<double>(std::numeric_limits<T>::lowest()))));
    }
  } else {
    fill(iso_);
  }
}

// Stage 2: the active cells (case neither 0 nor 255) of the rows whose bounding vertex rows are
// not all inside or all outside, found from the row masks, and their cube cases.
template <typename T>
void MetacellTriangulator<T>::ClassifyCells() {
  active_.clear();
  triangle_count_ = 0;
  const uint32_t full = LowBits(extent_[0] + 1), cells = LowBits(extent_[0]);
  for (int k = 0; k < extent_[2]; ++k) {
    for (int j = 0; j < extent_[1]; ++j) {
      const uint32_t* r = row_inside_.data() + j + side_ * k;
      const uint32_t r00 = r[0], r10 = r[1], r01 = r[side_], r11 = r[side_ + 1];
      if ((r00 | r10 | r01 | r11) == 0 || (r00 & r10 & r01 & r11) == full) continue;
      // Cell i is active unless its eight corners (bits i, i + 1 of the four rows) agree.
      const uint32_t any = r00 | r10 | r01 | r11, all = r00 & r10 & r01 & r11;
      const uint32_t active = (any | any >> 1) & ~(all & all >> 1) & cells;
      const uint32_t row = stride_[1] * static_cast<uint32_t>(j) + stride_[2] * static_cast<uint32_t>(k);
      for (uint32_t left = active; left != 0; left &= left - 1) {
        const int i = std::countr_zero(left);
        const uint32_t cube_case = ((r00 >> i) & 3) | kSwapPair[(r10 >> i) & 3] << 2 | ((r01 >> i) & 3) << 4 |
                                   kSwapPair[(r11 >> i) & 3] << 6;
        active_.push_back({row + static_cast<uint32_t>(i), static_cast<uint8_t>(cube_case)});
        triangle_count_ += static_cast<uint32_t>(table_[cube_case].count);
      }
    }
  }
}

// Stage 3: the intersected edges between real vertices (every such edge belongs to a real cell
// of the record, which is then active): per vertex row and axis, the set bits of the row XORs.
template <typename T>
void MetacellTriangulator<T>::CountVertices() {
  const std::array<int, 3>& ex = extent_;
  const uint32_t full = LowBits(ex[0] + 1);
  crossed_.clear();
  vertex_count_ = 0;
  // One pass per axis, each with its own row XOR (x: the row against itself shifted; y, z: against
  // the neighbouring row).
  auto scan = [&](uint8_t axis, int rows_y, int rows_z, auto crossed_of) {
    for (int k = 0; k < rows_z; ++k) {
      const uint32_t* rows = row_inside_.data() + side_ * k;
      for (int j = 0; j < rows_y; ++j) {
        const uint32_t crossed = crossed_of(rows + j);
        if (crossed == 0) continue;
        crossed_.push_back({crossed, axis, static_cast<uint8_t>(j), static_cast<uint8_t>(k)});
        vertex_count_ += RowBits(crossed);
      }
    }
  };
  const uint32_t x_edges = LowBits(ex[0]);
  const int side = side_;
  scan(0, ex[1] + 1, ex[2] + 1, [x_edges](const uint32_t* r) { return (*r ^ (*r >> 1)) & x_edges; });
  scan(1, ex[1], ex[2] + 1, [full](const uint32_t* r) { return (r[0] ^ r[1]) & full; });
  scan(2, ex[1] + 1, ex[2], [full, side](const uint32_t* r) { return (r[0] ^ r[side]) & full; });
}

// Stage 4: one vertex per intersected edge.
template <typename T>
void MetacellTriangulator<T>::EmitVertices() {
  const size_t first = batch_.vertex_count();
  batch_.positions.resize(3 * (first + vertex_count_));
  if (normals_) batch_.normals.resize(3 * (first + vertex_count_));
  uint32_t vertex = static_cast<uint32_t>(first);
  // Per axis its own loop, so that the axis is a constant inside it.
  auto emit_row = [&]<int kAxis>(const CrossedRow& row) {
    const int j = row.j, k = row.k;
    const uint32_t base = stride_[1] * static_cast<uint32_t>(j) + stride_[2] * static_cast<uint32_t>(k);
    const int row_planes = (kAxis != 1 && on_plane_[1][j]) + (kAxis != 2 && on_plane_[2][k]);
    for (uint32_t crossed = row.crossed; crossed != 0; crossed &= crossed - 1) {
      const int i = std::countr_zero(crossed);
      const int planes = row_planes + (kAxis != 0 && on_plane_[0][i]);
      EmitVertex<kAxis>(vertex++, base + static_cast<uint32_t>(i), {i, j, k}, planes);
    }
  };
  for (const CrossedRow& row : crossed_) {
    if (row.axis == 0) {
      emit_row.template operator()<0>(row);
    } else if (row.axis == 1) {
      emit_row.template operator()<1>(row);
    } else {
      emit_row.template operator()<2>(row);
    }
  }
}

// Stage 5: the triangles of the active cells, in batch vertex numbers.
template <typename T>
void MetacellTriangulator<T>::EmitTriangles() {
  const size_t first = batch_.triangles.size();
  batch_.triangles.resize(first + 3 * size_t{triangle_count_});
  uint32_t* out = batch_.triangles.data() + first;
  for (const ActiveCell& cell : active_) {
    const CubeCase& cube = table_[cell.cube_case];
    const uint32_t base = 3 * cell.vertex;
    for (int t = 0; t < cube.count; ++t) {
      for (uint8_t e : cube.triangles[t]) *out++ = slot_vertex_[base + edge_slot_offset_[e]];
    }
  }
}

template <typename T>
template <int kAxis>
void MetacellTriangulator<T>::EmitVertex(uint32_t vertex, uint32_t lower, const std::array<int, 3>& local,
                                         int planes) {
  slot_vertex_[3 * lower + static_cast<uint32_t>(kAxis)] = vertex;
  if (planes > 0) {
    const int64_t x = origin_[0] + local[0], y = origin_[1] + local[1], z = origin_[2] + local[2];
    const uint64_t edge =
        3 * static_cast<uint64_t>(x + dims_[0] * (y + dims_[1] * z)) + static_cast<uint64_t>(kAxis);
    batch_.shared.push_back({edge, vertex, static_cast<uint8_t>(1 << planes)});
  }
  const uint32_t upper = lower + stride_[kAxis];
  const double t =
      EdgeCrossing(static_cast<double>(values_[lower]), static_cast<double>(values_[upper]), iso_);
  float* position = batch_.positions.data() + 3 * size_t{vertex};
  for (int b = 0; b < 3; ++b)
    position[b] = static_cast<float>(b == kAxis ? coordinate_[b][local[b]] + t : coordinate_[b][local[b]]);
  if (normals_) EmitNormal(vertex, lower, upper, kAxis, local, t);
}

template <typename T>
void MetacellTriangulator<T>::EmitNormal(uint32_t vertex, uint32_t lower, uint32_t upper, int axis,
                                         const std::array<int, 3>& local, double t) {
  std::array<int, 3> upper_local = local;
  ++upper_local[axis];
  const std::array<double, 3> g0 = Gradient(lower, local), g1 = Gradient(upper, upper_local);
  std::array<double, 3> g;
  for (int b = 0; b < 3; ++b) g[b] = g0[b] + t * (g1[b] - g0[b]);
  const double length = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  float* normal = batch_.normals.data() + 3 * size_t{vertex};
  for (int b = 0; b < 3; ++b) normal[b] = length > 0 ? static_cast<float>(-g[b] / length) : 0.0f;
}

// Central differences where both neighbours are real vertices of the record, else one-sided.
template <typename T>
std::array<double, 3> MetacellTriangulator<T>::Gradient(uint32_t vertex,
                                                        const std::array<int, 3>& local) const {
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
