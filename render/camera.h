// CameraRays: the rays of a Camera (voxstore/camera.h, which defines them) and its projection.
// Thread safety: immutable after construction.
#pragma once


#include "voxstore/camera.h"
#include "voxstore/vec3.h"

namespace voxstore::render {

// The rays and the inverse mapping (projection) of one camera.
class CameraRays {
 public:
  explicit CameraRays(const Camera& camera);
  const Camera& camera() const { return camera_; }
  // Unit direction of the ray through pixel (i, j).
  Vec3 Direction(int i, int j) const;
  // Projects p onto the screen: (px, py) such that pixel (i, j)'s ray passes through
  // (i + ½, j + ½), and the depth of p along the view direction. Meaningful when depth > 0.
  void Project(const Vec3& p, double* px, double* py, double* depth) const;
  // Pixels per voxel at distance `depth` along the view direction.
  double PixelsPerVoxel(double depth) const { return camera_.height / (2 * s_ * depth); }

 private:
  Camera camera_;
  Vec3 f_, r_, u_;
  double s_ = 0, aspect_ = 1;
};

}  // namespace voxstore::render
