#include "tests/query/mesh_checks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace voxstore::query::testing {
namespace {

using Point = std::array<float, 3>;
using Triangle = std::array<Point, 3>;

Point PointOf(const Mesh& mesh, uint32_t v) {
  return {mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]};
}

std::vector<Point> SortedPoints(const Mesh& mesh) {
  std::vector<Point> points;
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) points.push_back(PointOf(mesh, v));
  std::sort(points.begin(), points.end());
  return points;
}

// Triangles as position triples rotated to start at their smallest point, sorted.
std::vector<Triangle> SortedTriangles(const Mesh& mesh) {
  std::vector<Triangle> triangles;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    Triangle tri = {PointOf(mesh, mesh.triangles[3 * t]), PointOf(mesh, mesh.triangles[3 * t + 1]),
                    PointOf(mesh, mesh.triangles[3 * t + 2])};
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    triangles.push_back(tri);
  }
  std::sort(triangles.begin(), triangles.end());
  return triangles;
}

std::string Describe(const Point& p) {
  std::ostringstream out;
  out << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return out.str();
}

}  // namespace

::testing::AssertionResult SameMesh(const Mesh& expected, const Mesh& actual) {
  if (expected.vertex_count() != actual.vertex_count() || expected.triangle_count() != actual.triangle_count()) {
    return ::testing::AssertionFailure() << "expected " << expected.vertex_count() << " vertices, "
                                         << expected.triangle_count() << " triangles; got " << actual.vertex_count()
                                         << " vertices, " << actual.triangle_count() << " triangles";
  }
  const std::vector<Point> pe = SortedPoints(expected), pa = SortedPoints(actual);
  for (size_t i = 0; i < pe.size(); ++i) {
    if (pe[i] != pa[i]) {
      return ::testing::AssertionFailure() << "sorted vertex " << i << ": expected " << Describe(pe[i]) << ", got "
                                           << Describe(pa[i]);
    }
  }
  const std::vector<Triangle> te = SortedTriangles(expected), ta = SortedTriangles(actual);
  for (size_t i = 0; i < te.size(); ++i) {
    if (te[i] != ta[i]) {
      return ::testing::AssertionFailure() << "sorted triangle " << i << ": expected " << Describe(te[i][0])
                                           << Describe(te[i][1]) << Describe(te[i][2]) << ", got "
                                           << Describe(ta[i][0]) << Describe(ta[i][1]) << Describe(ta[i][2]);
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult IsClosedOrientedManifold(const Mesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) ++directed[{mesh.triangles[3 * t + k], mesh.triangles[3 * t + (k + 1) % 3]}];
  }
  for (const auto& [edge, uses] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (uses != 1 || reverse == directed.end() || reverse->second != 1) {
      return ::testing::AssertionFailure() << "edge " << edge.first << "->" << edge.second << " used " << uses
                                           << " times, reverse "
                                           << (reverse == directed.end() ? 0 : reverse->second) << " times";
    }
  }
  return ::testing::AssertionSuccess();
}

double SurfaceArea(const Mesh& mesh) {
  double area = 0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Point a = PointOf(mesh, mesh.triangles[3 * t]), b = PointOf(mesh, mesh.triangles[3 * t + 1]),
                c = PointOf(mesh, mesh.triangles[3 * t + 2]);
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double v[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  return area;
}

int64_t EulerCharacteristic(const Mesh& mesh) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = mesh.triangles[3 * t + k], b = mesh.triangles[3 * t + (k + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return static_cast<int64_t>(mesh.vertex_count()) - static_cast<int64_t>(edges.size()) +
         static_cast<int64_t>(mesh.triangle_count());
}

}  // namespace voxstore::query::testing
