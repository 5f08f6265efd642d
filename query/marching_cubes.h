// Marching cubes: the cube numbering and the 256-case triangle table (Lorensen & Cline), built in
// code from one rule so that it reproduces the surface topology of VTK's marching-cubes table
// (the one vtkFlyingEdges3D and vtkMarchingCubes triangulate with).
//
// Inside rule (DESIGN.md): a corner is inside when its value >= λ. Bit i of a case index is set
// when corner i is inside; a cell is active when its case is neither 0 nor 255, i.e. when
// vmin < λ <= vmax over its corners.
//
// Corners (offsets from the cell's lowest vertex) and edges use VTK's numbering:
//   corners 0 (0,0,0) 1 (1,0,0) 2 (1,1,0) 3 (0,1,0) 4 (0,0,1) 5 (1,0,1) 6 (1,1,1) 7 (0,1,1)
//   edges   0 (0,1) 1 (1,2) 2 (3,2) 3 (0,3) 4 (4,5) 5 (5,6) 6 (7,6) 7 (4,7) 8 (0,4) 9 (1,5)
//           10 (3,7) 11 (2,6)
// Every edge is listed lower corner first, so an edge is also "the lower corner plus an axis".
//
// How the table is built: on each cube face the crossing points are joined in pairs; on a face
// whose inside corners are diagonal (an ambiguous face) the inside corners are always kept
// apart. Joining the face segments gives closed loops, oriented so that a triangle's normal
// (counter-clockwise winding) points from the inside corners to the outside ones, i.e. towards
// lower values; each loop is fanned from its lowest-numbered edge. Because neighbouring cells see
// the same face the same way, the surface has no cracks. This gives VTK's loops, orientation and
// triangle count in every case (checked against VTK by tests/query/vtk_flying_edges_test.cc);
// the diagonal chosen inside a loop of four or more points may differ from VTK's.
// Thread safety: the table is immutable after its (thread-safe) first construction.
#pragma once

#include <array>
#include <cstdint>

namespace voxstore::query {

inline constexpr int kMaxCaseTriangles = 5;

// Corner i of a cell sits at the cell's lowest vertex plus kCubeCorners[i] (x, y, z).
inline constexpr std::array<std::array<int, 3>, 8> kCubeCorners = {{
    {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};

// Edge e joins corners kCubeEdges[e][0] (the lower one) and kCubeEdges[e][1].
inline constexpr std::array<std::array<int, 2>, 12> kCubeEdges = {{
    {0, 1}, {1, 2}, {3, 2}, {0, 3}, {4, 5}, {5, 6}, {7, 6}, {4, 7}, {0, 4}, {1, 5}, {3, 7}, {2, 6}}};

// Axis (0 = x, 1 = y, 2 = z) along which edge e runs.
inline constexpr std::array<int, 12> kCubeEdgeAxis = {0, 1, 0, 1, 0, 1, 0, 1, 2, 2, 2, 2};

// The triangles of one case: `count` triangles, each three cube edges (counter-clockwise seen
// from the outside, lower-valued side).
struct CubeCase {
  int count = 0;
  std::array<std::array<uint8_t, 3>, kMaxCaseTriangles> triangles{};
};

using MarchingCubesTable = std::array<CubeCase, 256>;

// The table, built on first use.
const MarchingCubesTable& GetMarchingCubesTable();

// Case index of a cell from its eight corner values, in corner order.
template <typename T>
inline int CubeCaseIndex(const std::array<T, 8>& corners, double iso) {
  int index = 0;
  for (int i = 0; i < 8; ++i) {
    if (static_cast<double>(corners[i]) >= iso) index |= 1 << i;
  }
  return index;
}

// Where λ crosses the edge from value v0 (lower end, at parameter 0) to v1 (upper end): the
// linear-interpolation parameter (λ − v0) / (v1 − v0) in [0, 1]. REQUIRES: exactly one of v0, v1
// is inside. Every voxstore path computes vertex positions with this function, so a vertex shared
// by several cells or metacells gets the same coordinates whichever computes it.
inline double EdgeCrossing(double v0, double v1, double iso) { return (iso - v0) / (v1 - v0); }

}  // namespace voxstore::query
