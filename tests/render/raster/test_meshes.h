// Meshes and frame helpers shared by the rasterizer and compositing tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "render/camera.h"

namespace voxstore::render::testing {

struct TestMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  uint32_t AddVertex(double x, double y, double z) {
    positions.insert(positions.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
    return static_cast<uint32_t>(positions.size() / 3 - 1);
  }
  void AddTriangle(uint32_t a, uint32_t b, uint32_t c) { indices.insert(indices.end(), {a, b, c}); }
  size_t triangles() const { return indices.size() / 3; }
};

// A latitude-longitude sphere: `rings` bands of `segments` quads, all vertices on the sphere.
inline void AddSphere(TestMesh* mesh, const Vec3& c, double radius, int rings, int segments) {
  const uint32_t first = static_cast<uint32_t>(mesh->positions.size() / 3);
  for (int a = 0; a <= rings; ++a) {
    const double phi = std::numbers::pi * a / rings;
    for (int b = 0; b < segments; ++b) {
      const double theta = 2 * std::numbers::pi * b / segments;
      mesh->AddVertex(c.x + radius * std::sin(phi) * std::cos(theta), c.y + radius * std::sin(phi) * std::sin(theta),
                      c.z + radius * std::cos(phi));
    }
  }
  const auto v = [&](int a, int b) { return first + static_cast<uint32_t>(a * segments + b % segments); };
  for (int a = 0; a < rings; ++a) {
    for (int b = 0; b < segments; ++b) {
      if (a > 0) mesh->AddTriangle(v(a, b), v(a + 1, b), v(a, b + 1));
      if (a + 1 < rings) mesh->AddTriangle(v(a, b + 1), v(a + 1, b), v(a + 1, b + 1));
    }
  }
}

// `count` random triangles with corners in the box [lo, hi]^3, some of them sharing planes.
inline void AddRandomTriangles(TestMesh* mesh, int count, double lo, double hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  for (int t = 0; t < count; ++t) {
    const uint32_t a = mesh->AddVertex(u(rng), u(rng), u(rng));
    const uint32_t b = mesh->AddVertex(u(rng), u(rng), u(rng));
    const uint32_t c = mesh->AddVertex(u(rng), u(rng), u(rng));
    mesh->AddTriangle(a, b, c);
    if (t % 4 == 0) mesh->AddTriangle(c, a, b);  // the same triangle again, from another corner
  }
}

inline Camera LookAt(const Vec3& eye, const Vec3& center, const Vec3& up, double fovy_deg, int width, int height) {
  Camera camera;
  camera.eye = eye;
  camera.center = center;
  camera.up = up;
  camera.fovy_deg = fovy_deg;
  camera.width = width;
  camera.height = height;
  return camera;
}

// Two intersecting spheres, random triangles, and in front of them a crease on the centre column
// of CompositeSceneCamera (when its width is odd): equal depths in different shades.
inline TestMesh CompositeScene() {
  TestMesh mesh;
  AddSphere(&mesh, {0, 0, 0}, 6, 16, 32);
  AddSphere(&mesh, {3, 1, 2}, 4, 12, 24);
  AddRandomTriangles(&mesh, 200, -9, 9, 17);
  const uint32_t top = mesh.AddVertex(0, 12, 4), bottom = mesh.AddVertex(0, 12, -4);
  mesh.AddTriangle(top, bottom, mesh.AddVertex(-6, 14, 0));
  mesh.AddTriangle(top, bottom, mesh.AddVertex(-5, 10, 3));
  return mesh;
}

inline Camera CompositeSceneCamera(int width, int height) {
  return LookAt({0, 30, 0}, {0, 0, 0}, {0, 0, 1}, 45, width, height);
}

// The indices of the triangles that rank `rank` of `size` draws: a scattered share.
inline std::vector<uint32_t> ShareOfTriangles(const TestMesh& mesh, int rank, int size) {
  std::vector<uint32_t> mine;
  for (size_t t = 0; t < mesh.triangles(); ++t) {
    if (static_cast<int>((t * 7 + 3) % size) == rank) {
      mine.insert(mine.end(), mesh.indices.begin() + 3 * t, mesh.indices.begin() + 3 * t + 3);
    }
  }
  return mine;
}

}  // namespace voxstore::render::testing
