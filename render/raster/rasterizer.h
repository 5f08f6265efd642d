// Rasterizer: a software z-buffer triangle rasterizer into the renderer's Image (RGBA + Z).
//
// It draws triangles with the camera of DESIGN.md (render/camera.h): pixel (i, j) is covered when
// its centre (i + ½, j + ½) lies inside the triangle's projection, with the top-left fill rule so
// an edge shared by two triangles draws its pixels once. A fragment's Z is the Euclidean distance
// from the eye to the triangle's plane along the pixel's ray (the EXR convention; +inf where
// nothing was drawn), its colour is diffuse headlight shading from the triangle's normal,
// albedo · (ambient + (1 − ambient)·|n·d|), alpha 1. The depth test uses FragmentCloser
// (fragment_order.h), a total order, so the frame does not depend on the order of the triangles:
// any partition of a mesh, rasterized piecewise and merged with the same order, gives the same
// frame bit for bit. Parts of triangles nearer than `near` along the view direction are clipped.
// Triangles arrive as plain float arrays (x, y, z per vertex, three indices per triangle), so a
// mesh can be drawn while it streams. The Rasterizer owns its frame. Thread safety: none; one
// thread at a time.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>

#include "render/camera.h"
#include "render/image.h"
#include "voxstore/status.h"

namespace voxstore::render {

struct RasterOptions {
  // Surface colour, linear RGB in [0, 1]. Default: light grey.
  std::array<float, 3> albedo = {0.8f, 0.8f, 0.8f};
  // Share of the colour that does not depend on the angle to the eye. Default 0.15.
  float ambient = 0.15f;
  // Distance of the near clipping plane from the eye along the view direction, voxels. Default 1e-3.
  double near = 1e-3;
};

struct RasterStats {
  uint64_t triangles = 0;        // given to AddTriangles
  uint64_t degenerate = 0;       // zero area in space, or wholly nearer than the near plane (skipped)
  uint64_t near_clipped = 0;     // crossed the near plane and were clipped
  uint64_t fragments = 0;        // covered pixel centres, before the depth test
  uint64_t depth_writes = 0;     // fragments that won the depth test when they arrived
};

class Rasterizer {
 public:
  // REQUIRES: ValidateCamera(camera) is OK. The frame starts empty (RGBA 0, Z +inf).
  explicit Rasterizer(const Camera& camera, const RasterOptions& options = {});

  // Draws indices.size() / 3 triangles whose corners index `positions` (x, y, z per vertex).
  // An index past the last vertex, or an index count not a multiple of 3, is an InvalidArgument
  // error and draws nothing of this call.
  Status AddTriangles(std::span<const float> positions, std::span<const uint32_t> indices);

  const Camera& camera() const { return rays_.camera(); }
  const Image& image() const { return image_; }
  Image TakeImage() { return std::move(image_); }
  const RasterStats& stats() const { return stats_; }

 private:
  void DrawTriangle(const Vec3& a, const Vec3& b, const Vec3& c);
  CameraRays rays_;
  RasterOptions options_;
  Image image_;
  RasterStats stats_;
};

}  // namespace voxstore::render
