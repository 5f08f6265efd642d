#include "query/marching_cubes.h"

#include <array>
#include <map>
#include <set>
#include <utility>

#include <gtest/gtest.h>

namespace voxstore::query {
namespace {

bool Inside(int cube_case, int corner) { return (cube_case >> corner) & 1; }

// Directed triangle sides used by one triangle only: the polygon outlines on the cube faces.
std::set<std::pair<int, int>> Outline(const CubeCase& cube) {
  std::map<std::pair<int, int>, int> uses;
  for (int t = 0; t < cube.count; ++t) {
    for (int k = 0; k < 3; ++k) ++uses[{cube.triangles[t][k], cube.triangles[t][(k + 1) % 3]}];
  }
  std::set<std::pair<int, int>> outline;
  for (const auto& [side, n] : uses) {
    if (!uses.contains({side.second, side.first})) outline.insert(side);
  }
  return outline;
}

// The corner set (bitmask) of edge e.
int EdgeCorners(int e) { return (1 << kCubeEdges[e][0]) | (1 << kCubeEdges[e][1]); }

// The cube faces as corner bitmasks with their axis and side.
struct Face {
  int corners;
  int axis, side;
};
std::vector<Face> Faces() {
  std::vector<Face> faces;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      int corners = 0;
      for (int c = 0; c < 8; ++c) {
        if (kCubeCorners[c][axis] == side) corners |= 1 << c;
      }
      faces.push_back({corners, axis, side});
    }
  }
  return faces;
}

TEST(MarchingCubesTableTest, EmptyAndFullCellsHaveNoTriangles) {
  EXPECT_EQ(GetMarchingCubesTable()[0].count, 0);
  EXPECT_EQ(GetMarchingCubesTable()[255].count, 0);
}

TEST(MarchingCubesTableTest, EveryCrossedEdgeAndOnlyThoseCarryAVertex) {
  for (int c = 1; c < 255; ++c) {
    std::set<int> used;
    const CubeCase& cube = GetMarchingCubesTable()[c];
    for (int t = 0; t < cube.count; ++t) used.insert(cube.triangles[t].begin(), cube.triangles[t].end());
    for (int e = 0; e < 12; ++e) {
      const bool crossed = Inside(c, kCubeEdges[e][0]) != Inside(c, kCubeEdges[e][1]);
      EXPECT_EQ(used.contains(e), crossed) << "case " << c << " edge " << e;
    }
  }
}

TEST(MarchingCubesTableTest, OutlinesAreClosedLoopsOnCubeFaces) {
  for (int c = 1; c < 255; ++c) {
    const std::set<std::pair<int, int>> outline = Outline(GetMarchingCubesTable()[c]);
    std::map<int, int> out_degree, in_degree;
    for (const auto& [from, to] : outline) {
      ++out_degree[from];
      ++in_degree[to];
      // Both edges lie on one cube face: their four corners share a coordinate.
      const int corners = EdgeCorners(from) | EdgeCorners(to);
      bool on_face = false;
      for (const Face& f : Faces()) on_face |= (corners & ~f.corners) == 0;
      EXPECT_TRUE(on_face) << "case " << c << " side " << from << "-" << to;
    }
    for (const auto& [edge, n] : out_degree) EXPECT_EQ(n, 1) << "case " << c << " edge " << edge;
    for (const auto& [edge, n] : in_degree) EXPECT_EQ(n, 1) << "case " << c << " edge " << edge;
  }
}

// Two cells that agree on a face draw the same segments on it (so the surface has no cracks), and
// on an ambiguous face the inside corners are kept apart.
TEST(MarchingCubesTableTest, FaceSegmentsDependOnlyOnTheFaceCorners) {
  for (const Face& face : Faces()) {
    std::map<int, std::set<std::pair<int, int>>> segments_of_face_case;
    for (int c = 1; c < 255; ++c) {
      std::set<std::pair<int, int>> on_face;
      for (auto [from, to] : Outline(GetMarchingCubesTable()[c])) {
        if (((EdgeCorners(from) | EdgeCorners(to)) & ~face.corners) == 0) on_face.insert(std::minmax(from, to));
      }
      auto [it, inserted] = segments_of_face_case.try_emplace(c & face.corners, on_face);
      EXPECT_EQ(it->second, on_face) << "case " << c << " face axis " << face.axis << " side " << face.side;
      // Ambiguous face: each segment cuts off one inside corner (both its edges touch it).
      if (on_face.size() == 2) {
        for (auto [a, b] : on_face) {
          const int common = EdgeCorners(a) & EdgeCorners(b);
          ASSERT_NE(common, 0) << "case " << c;
          EXPECT_TRUE(c & common) << "case " << c << ": segment " << a << "-" << b << " cuts off an outside corner";
        }
      }
    }
  }
}

// With one corner inside, the triangle faces away from it (towards lower values).
TEST(MarchingCubesTableTest, TrianglesFaceTheOutside) {
  for (int corner = 0; corner < 8; ++corner) {
    const CubeCase& cube = GetMarchingCubesTable()[1 << corner];
    ASSERT_EQ(cube.count, 1);
    std::array<std::array<double, 3>, 3> p;
    for (int k = 0; k < 3; ++k) {
      const int e = cube.triangles[0][k];
      for (int a = 0; a < 3; ++a) p[k][a] = 0.5 * (kCubeCorners[kCubeEdges[e][0]][a] + kCubeCorners[kCubeEdges[e][1]][a]);
    }
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double away = 0;
    for (int a = 0; a < 3; ++a) away += n[a] * (p[0][a] - kCubeCorners[corner][a]);
    EXPECT_GT(away, 0) << "corner " << corner;
  }
}

TEST(MarchingCubesTableTest, CaseIndexUsesValueAtLeastIso) {
  const std::array<int, 8> corners = {5, 4, 5, 6, 3, 5, 7, 0};
  EXPECT_EQ(CubeCaseIndex(corners, 5.0), 0b01101101);
  EXPECT_DOUBLE_EQ(EdgeCrossing(4.0, 8.0, 5.0), 0.25);
  EXPECT_DOUBLE_EQ(EdgeCrossing(5.0, 3.0, 5.0), 0.0);
}

}  // namespace
}  // namespace voxstore::query
