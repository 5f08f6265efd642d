#include "render/raster/rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "tests/render/raster/test_meshes.h"

namespace voxstore::render {
namespace {

using testing::AddRandomTriangles;
using testing::AddSphere;
using testing::LookAt;
using testing::TestMesh;

constexpr float kInf = std::numeric_limits<float>::infinity();

// Ray–triangle intersection (Möller–Trumbore) as the independent oracle: the distance along the
// unit ray and how far inside the triangle the hit is (the smallest barycentric coordinate).
struct Hit {
  double t, margin;
};
std::optional<Hit> Intersect(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, p = Cross(d, e2);
  const double det = Dot(e1, p);
  if (det == 0) return std::nullopt;
  const Vec3 s = o - a;
  const double u = Dot(s, p) / det;
  const Vec3 q = Cross(s, e1);
  const double v = Dot(d, q) / det;
  return Hit{Dot(e2, q) / det, std::min({u, v, 1 - u - v})};
}

Vec3 Corner(const TestMesh& mesh, uint32_t v) {
  return {mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]};
}

Image Rasterize(const Camera& camera, const TestMesh& mesh, RasterStats* stats = nullptr) {
  Rasterizer rasterizer(camera);
  EXPECT_TRUE(rasterizer.AddTriangles(mesh.positions, mesh.indices).ok());
  if (stats) *stats = rasterizer.stats();
  return rasterizer.TakeImage();
}

TEST(RasterizerTest, CoversThePixelCentresInsideATriangleAtThePlaneDistance) {
  const Camera camera = LookAt({3, -30, 2}, {0, 0, 0}, {0, 0, 1}, 40, 64, 48);
  const CameraRays rays(camera);
  const RasterOptions options;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-8, 8);
  for (int trial = 0; trial < 40; ++trial) {
    TestMesh mesh;
    mesh.AddTriangle(mesh.AddVertex(u(rng), u(rng), u(rng)), mesh.AddVertex(u(rng), u(rng), u(rng)),
                     mesh.AddVertex(u(rng), u(rng), u(rng)));
    const Vec3 a = Corner(mesh, 0), b = Corner(mesh, 1), c = Corner(mesh, 2);
    const Vec3 n = Normalize(Cross(b - a, c - a));
    const Image image = Rasterize(camera, mesh);
    int covered = 0;
    for (int j = 0; j < camera.height; ++j) {
      for (int i = 0; i < camera.width; ++i) {
        const Vec3 d = rays.Direction(i, j);
        const auto hit = Intersect(camera.eye, d, a, b, c);
        const size_t p = image.Index(i, j);
        if (!hit || hit->margin < -1e-7) {
          EXPECT_EQ(image.depth[p], kInf) << "trial " << trial << " pixel " << i << "," << j;
          EXPECT_EQ(image.rgba[4 * p + 3], 0.0f);
        } else if (hit->margin > 1e-7) {
          ++covered;
          EXPECT_NEAR(image.depth[p], hit->t, 1e-5 * hit->t) << "trial " << trial << " pixel " << i << "," << j;
          const double shade = options.ambient + (1 - options.ambient) * std::abs(Dot(n, d));
          EXPECT_NEAR(image.rgba[4 * p], options.albedo[0] * shade, 1e-6);
          EXPECT_EQ(image.rgba[4 * p + 3], 1.0f);
        }
      }
    }
    if (trial == 0) {
      EXPECT_GT(covered, 0);
    }
  }
}

TEST(RasterizerTest, SphereMeshDepthLiesBetweenTheSphereAndItsInscribedSphere) {
  const Vec3 centre{20, 30, 10};
  const double radius = 10;
  constexpr int kRings = 48, kSegments = 96;
  TestMesh mesh;
  AddSphere(&mesh, centre, radius, kRings, kSegments);
  // Every facet lies outside the sphere whose radius is R cos(largest angular step).
  const double inner = radius * std::cos(2 * std::numbers::pi / kSegments * std::sqrt(2.0));
  const Camera camera = LookAt({50, -10, 25}, centre, {0, 0, 1}, 35, 96, 80);
  const CameraRays rays(camera);
  const Image image = Rasterize(camera, mesh);
  int inside = 0;
  for (int j = 0; j < camera.height; ++j) {
    for (int i = 0; i < camera.width; ++i) {
      const Vec3 d = rays.Direction(i, j);
      const Vec3 m = centre - camera.eye;
      const double along = Dot(m, d), miss2 = Dot(m, m) - along * along;
      const float z = image.depth[image.Index(i, j)];
      if (miss2 > radius * radius * 1.0001) {
        EXPECT_EQ(z, kInf) << i << "," << j;
      } else if (miss2 < inner * inner * 0.9999) {
        ++inside;
        const double outer_t = along - std::sqrt(radius * radius - miss2);
        const double inner_t = along - std::sqrt(inner * inner - miss2);
        EXPECT_GE(z, outer_t * (1 - 1e-6)) << i << "," << j;
        EXPECT_LE(z, inner_t * (1 + 1e-6)) << i << "," << j;
      }
    }
  }
  EXPECT_GT(inside, 1000);
}

TEST(RasterizerTest, SharedEdgesAndVerticesDrawTheirPixelsOnce) {
  // Seen head on with an odd image size, the axes project onto pixel-centre columns and rows
  // exactly, so the spokes of this pinwheel and its hub pass through pixel centres.
  const Camera camera = LookAt({0, 0, 20}, {0, 0, 0}, {0, 1, 0}, 40, 31, 31);
  TestMesh mesh;
  const uint32_t hub = mesh.AddVertex(0, 0, 0);
  const double r = 5;
  uint32_t ring[8];
  for (int k = 0; k < 8; ++k) {
    const double angle = std::numbers::pi / 4 * k;
    const double scale = k % 2 ? std::sqrt(2.0) : 1.0;  // the ring is a square
    const double x = std::round(scale * std::cos(angle)) * r, y = std::round(scale * std::sin(angle)) * r;
    ring[k] = mesh.AddVertex(x, y, 0);
  }
  for (int k = 0; k < 8; ++k) mesh.AddTriangle(hub, ring[k], ring[(k + 1) % 8]);
  RasterStats stats;
  const Image image = Rasterize(camera, mesh, &stats);
  uint64_t drawn = 0;
  for (float z : image.depth) drawn += z != kInf;
  EXPECT_EQ(stats.fragments, drawn);
  EXPECT_EQ(stats.depth_writes, drawn);
  // The hub's column and row are drawn without gaps across the square.
  const CameraRays rays(camera);
  double px0, py0, px1, py1, depth;
  rays.Project({-r, r, 0}, &px0, &py0, &depth);
  rays.Project({r, -r, 0}, &px1, &py1, &depth);
  for (int j = 0; j < camera.height; ++j) {
    for (int i = 0; i < camera.width; ++i) {
      const bool inside = i + 0.5 > px0 && i + 0.5 < px1 && j + 0.5 > py0 && j + 0.5 < py1;
      if (inside) {
        EXPECT_NE(image.depth[image.Index(i, j)], kInf) << i << "," << j;
      }
    }
  }
  EXPECT_GT(drawn, 100u);
}

TEST(RasterizerTest, AJitteredGridCoversEveryInteriorPixelExactlyOnce) {
  const Camera camera = LookAt({0, -40, 0}, {0, 0, 0}, {0, 0, 1}, 30, 80, 60);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  constexpr int kCells = 12;
  TestMesh mesh;
  for (int a = 0; a <= kCells; ++a) {
    for (int b = 0; b <= kCells; ++b) {
      const bool border = a == 0 || b == 0 || a == kCells || b == kCells;
      mesh.AddVertex(a - kCells / 2.0 + (border ? 0 : jitter(rng)), jitter(rng), b - kCells / 2.0 + (border ? 0 : jitter(rng)));
    }
  }
  const auto v = [](int a, int b) { return static_cast<uint32_t>(a * (kCells + 1) + b); };
  for (int a = 0; a < kCells; ++a) {
    for (int b = 0; b < kCells; ++b) {
      mesh.AddTriangle(v(a, b), v(a + 1, b), v(a + 1, b + 1));
      mesh.AddTriangle(v(a, b), v(a + 1, b + 1), v(a, b + 1));
    }
  }
  RasterStats stats;
  const Image image = Rasterize(camera, mesh, &stats);
  uint64_t drawn = 0;
  for (float z : image.depth) drawn += z != kInf;
  EXPECT_EQ(stats.fragments, drawn);
  EXPECT_GT(drawn, 1000u);
}

TEST(RasterizerTest, TheFrameDoesNotDependOnTriangleOrderOrBatches) {
  TestMesh mesh;
  AddSphere(&mesh, {0, 0, 0}, 6, 16, 32);
  AddSphere(&mesh, {3, 1, 2}, 4, 12, 24);  // intersects the first
  AddRandomTriangles(&mesh, 300, -9, 9, 11);
  const Camera camera = LookAt({25, 18, 12}, {0, 0, 0}, {0, 0, 1}, 45, 120, 90);
  const Image reference = Rasterize(camera, mesh);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<size_t> order(mesh.triangles());
    for (size_t t = 0; t < order.size(); ++t) order[t] = t;
    std::shuffle(order.begin(), order.end(), rng);
    Rasterizer rasterizer(camera);
    std::vector<uint32_t> batch;
    for (size_t k = 0; k < order.size(); ++k) {
      batch.insert(batch.end(), mesh.indices.begin() + 3 * order[k], mesh.indices.begin() + 3 * order[k] + 3);
      if (batch.size() == 3u * (7 + trial) || k + 1 == order.size()) {
        ASSERT_TRUE(rasterizer.AddTriangles(mesh.positions, batch).ok());
        batch.clear();
      }
    }
    EXPECT_EQ(rasterizer.image().depth, reference.depth) << "trial " << trial;
    EXPECT_EQ(rasterizer.image().rgba, reference.rgba) << "trial " << trial;
  }
}

TEST(RasterizerTest, EqualDepthsAreSettledByColourNotByArrival) {
  // Two triangles meet at a crease on the centre column, both on its right on screen; on that
  // column both are at the same distance, in different shades.
  const Camera camera = LookAt({0, 0, 20}, {0, 0, 0}, {0, 1, 0}, 40, 31, 31);
  TestMesh ab, ba;
  for (TestMesh* mesh : {&ab, &ba}) {
    const uint32_t top = mesh->AddVertex(0, 5, 0), bottom = mesh->AddVertex(0, -5, 0);
    const uint32_t far = mesh->AddVertex(5, 0, -3), near = mesh->AddVertex(4, 1, 6);
    if (mesh == &ab) {
      mesh->AddTriangle(top, bottom, far);
      mesh->AddTriangle(top, bottom, near);
    } else {
      mesh->AddTriangle(top, bottom, near);
      mesh->AddTriangle(top, bottom, far);
    }
  }
  const Image first = Rasterize(camera, ab), second = Rasterize(camera, ba);
  EXPECT_EQ(first.depth, second.depth);
  EXPECT_EQ(first.rgba, second.rgba);
}

TEST(RasterizerTest, ClipsTrianglesAtTheNearPlane) {
  // A floor under the eye that extends behind it, and a triangle wholly behind the eye.
  const Camera camera = LookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60, 64, 64);
  TestMesh mesh;
  mesh.AddTriangle(mesh.AddVertex(-100, -5, -100), mesh.AddVertex(100, -5, -100), mesh.AddVertex(0, -5, 100));
  mesh.AddTriangle(mesh.AddVertex(-1, -1, 5), mesh.AddVertex(1, -1, 5), mesh.AddVertex(0, 1, 5));
  RasterStats stats;
  const Image image = Rasterize(camera, mesh, &stats);
  EXPECT_EQ(stats.near_clipped, 1u);
  EXPECT_EQ(stats.degenerate, 1u);
  const CameraRays rays(camera);
  int covered = 0;
  for (int j = 0; j < camera.height; ++j) {
    for (int i = 0; i < camera.width; ++i) {
      const Vec3 d = rays.Direction(i, j);
      const auto hit = Intersect(camera.eye, d, Corner(mesh, 0), Corner(mesh, 1), Corner(mesh, 2));
      const float z = image.depth[image.Index(i, j)];
      if (hit && hit->t > 0 && hit->margin > 1e-7) {
        ++covered;
        EXPECT_NEAR(z, hit->t, 1e-5 * hit->t) << i << "," << j;
      } else if (!hit || hit->t < 0 || hit->margin < -1e-7) {
        EXPECT_EQ(z, kInf) << i << "," << j;
      }
    }
  }
  EXPECT_GT(covered, 500);
}

TEST(RasterizerTest, RejectsIndicesPastTheVertices) {
  Rasterizer rasterizer(LookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 30, 8, 8));
  const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<uint32_t> bad = {0, 1, 3};
  EXPECT_EQ(rasterizer.AddTriangles(positions, bad).message(), "rasterizer: triangle index 3 past the 3 vertices given");
  const std::vector<uint32_t> partial = {0, 1};
  EXPECT_FALSE(rasterizer.AddTriangles(positions, partial).ok());
  EXPECT_EQ(rasterizer.stats().triangles, 0u);
}

}  // namespace
}  // namespace voxstore::render
