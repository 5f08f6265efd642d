#include "render/raster/rasterizer.h"

#include <algorithm>
#include <cmath>

#include "render/raster/fragment_order.h"

namespace voxstore::render {
namespace {

struct ScreenPoint {
  double x, y;
};

bool Before(const ScreenPoint& a, const ScreenPoint& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

bool Before(const Vec3& a, const Vec3& b) {
  return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

// One edge of a screen triangle as an edge function that is positive inside. It is evaluated from
// the edge's canonical orientation (lower endpoint first), so the two triangles that share an edge
// see exactly opposite values at every pixel centre and the fill rule can give the pixels on it
// to exactly one of them.
class EdgeFunction {
 public:
  EdgeFunction(const ScreenPoint& a, const ScreenPoint& b) {
    const bool forward = Before(a, b);
    lo_ = forward ? a : b;
    const ScreenPoint& hi = forward ? b : a;
    dx_ = hi.x - lo_.x;
    dy_ = hi.y - lo_.y;
    factor_ = forward ? 1 : -1;
  }
  double operator()(double x, double y) const { return factor_ * (dx_ * (y - lo_.y) - dy_ * (x - lo_.x)); }
  // Makes the side of `inside` positive; false when `inside` lies on the edge's line.
  bool Orient(const ScreenPoint& inside) {
    const double w = (*this)(inside.x, inside.y);
    if (w == 0) return false;
    if (w < 0) factor_ = -factor_;
    // Top-left rule (row 0 at the top): a pixel centre on the edge belongs to this triangle when
    // the interior lies to the edge's right (a left edge) or, for a horizontal edge, below it.
    const double gx = -factor_ * dy_, gy = factor_ * dx_;
    owns_line_ = gx > 0 || (gx == 0 && gy > 0);
    return true;
  }
  bool Covers(double x, double y) const {
    const double w = (*this)(x, y);
    return w > 0 || (w == 0 && owns_line_);
  }

 private:
  ScreenPoint lo_;
  double dx_ = 0, dy_ = 0, factor_ = 1;
  bool owns_line_ = false;
};

// What every pixel of one triangle needs: its plane and the bounds its ray distances lie in.
struct Surface {
  Vec3 normal;  // unit
  Vec3 point;   // a corner
  double min_distance = 0, max_distance = 0;
};

// Where fragments go: the frame, its camera and options, the statistics.
struct Target {
  const CameraRays& rays;
  const RasterOptions& options;
  Image& image;
  RasterStats& stats;
};

void ScanTriangle(const ScreenPoint& p0, const ScreenPoint& p1, const ScreenPoint& p2, const Surface& surface,
                  const Target& target) {
  EdgeFunction edges[3] = {{p1, p2}, {p2, p0}, {p0, p1}};
  const ScreenPoint* opposite[3] = {&p0, &p1, &p2};
  for (int k = 0; k < 3; ++k) {
    if (!edges[k].Orient(*opposite[k])) return;  // no area on screen
  }
  Image& image = target.image;
  const int w = image.width, h = image.height;
  const double i0 = std::max(0.0, std::ceil(std::min({p0.x, p1.x, p2.x}) - 0.5));
  const double i1 = std::min(w - 1.0, std::floor(std::max({p0.x, p1.x, p2.x}) - 0.5));
  const double j0 = std::max(0.0, std::ceil(std::min({p0.y, p1.y, p2.y}) - 0.5));
  const double j1 = std::min(h - 1.0, std::floor(std::max({p0.y, p1.y, p2.y}) - 0.5));
  if (i0 > i1 || j0 > j1) return;
  const Vec3 to_plane = surface.point - target.rays.camera().eye;
  const double plane_distance = Dot(surface.normal, to_plane);
  for (int j = static_cast<int>(j0); j <= static_cast<int>(j1); ++j) {
    const double y = j + 0.5;
    for (int i = static_cast<int>(i0); i <= static_cast<int>(i1); ++i) {
      const double x = i + 0.5;
      if (!edges[0].Covers(x, y) || !edges[1].Covers(x, y) || !edges[2].Covers(x, y)) continue;
      ++target.stats.fragments;
      const Vec3 d = target.rays.Direction(i, j);
      const double cosine = Dot(surface.normal, d);
      double t = plane_distance / cosine;
      // Rounding near silhouettes can push the hit off the triangle; its distance stays within these bounds.
      if (!(t >= surface.min_distance)) t = surface.min_distance;
      t = std::min(t, surface.max_distance);
      const RasterOptions& o = target.options;
      const double shade = o.ambient + (1 - o.ambient) * std::abs(cosine);
      const float fragment[4] = {static_cast<float>(o.albedo[0] * shade), static_cast<float>(o.albedo[1] * shade),
                                 static_cast<float>(o.albedo[2] * shade), 1.0f};
      const float z = static_cast<float>(t);
      const size_t p = image.Index(i, j);
      float* rgba = &image.rgba[4 * p];
      if (FragmentCloser(z, fragment, image.depth[p], rgba)) {
        image.depth[p] = z;
        std::copy(fragment, fragment + 4, rgba);
        ++target.stats.depth_writes;
      }
    }
  }
}

}  // namespace

Rasterizer::Rasterizer(const Camera& camera, const RasterOptions& options)
    : rays_(camera), options_(options), image_(camera.width, camera.height) {}

Status Rasterizer::AddTriangles(std::span<const float> positions, std::span<const uint32_t> indices) {
  if (indices.size() % 3 != 0) {
    return Status::InvalidArgument("rasterizer: " + std::to_string(indices.size()) +
                                   " triangle indices, expected a multiple of 3");
  }
  const size_t vertices = positions.size() / 3;
  for (uint32_t index : indices) {
    if (index >= vertices) {
      return Status::InvalidArgument("rasterizer: triangle index " + std::to_string(index) + " past the " +
                                     std::to_string(vertices) + " vertices given");
    }
  }
  const auto corner = [&](uint32_t v) {
    return Vec3{positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]};
  };
  for (size_t t = 0; t < indices.size(); t += 3) {
    DrawTriangle(corner(indices[t]), corner(indices[t + 1]), corner(indices[t + 2]));
  }
  stats_.triangles += indices.size() / 3;
  return Status::Ok();
}

void Rasterizer::DrawTriangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = Cross(b - a, c - a);
  const double length = Length(n);
  const Vec3 corners[3] = {a, b, c};
  ScreenPoint screen[3];
  double depth[3];
  for (int k = 0; k < 3; ++k) rays_.Project(corners[k], &screen[k].x, &screen[k].y, &depth[k]);
  const auto in_front = [&](int k) { return depth[k] >= options_.near; };
  const int in_count = in_front(0) + in_front(1) + in_front(2);
  if (!(length > 0) || in_count == 0) {
    ++stats_.degenerate;
    return;
  }
  const Vec3& eye = rays_.camera().eye;
  Surface surface{n * (1 / length), a, options_.near,
                  std::max({Length(a - eye), Length(b - eye), Length(c - eye)})};

  // Clip against the near plane (Sutherland–Hodgman): at most four corners. A crossing point is
  // computed from the edge's endpoints in canonical order, so a shared edge is cut at one point.
  ScreenPoint polygon[4];
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    const int next = (k + 1) % 3;
    if (in_front(k)) polygon[count++] = screen[k];
    if (in_front(k) != in_front(next)) {
      const bool forward = Before(corners[k], corners[next]);
      const int lo = forward ? k : next, hi = forward ? next : k;
      const double s = (options_.near - depth[lo]) / (depth[hi] - depth[lo]);
      const Vec3 cut = corners[lo] + (corners[hi] - corners[lo]) * s;
      double ignored;
      rays_.Project(cut, &polygon[count].x, &polygon[count].y, &ignored);
      ++count;
    }
  }
  if (in_count < 3) ++stats_.near_clipped;
  const Target target{rays_, options_, image_, stats_};
  for (int k = 1; k + 1 < count; ++k) ScanTriangle(polygon[0], polygon[k], polygon[k + 1], surface, target);
}

}  // namespace voxstore::render
