// Camera: the perspective camera of DESIGN.md ("Camera (JSON)"), its rays and its projection, and
// the far / close views of dissertation §5.6.
//
// With f = normalize(center − eye), r = normalize(f × up), u = r × f and s = tan(fovy/2), pixel
// (i, j) (column i, row j, row 0 at the top) shoots the ray from eye along
// normalize(f + ((i + ½)/w·2 − 1)·s·(w/h)·r + (1 − (j + ½)/h·2)·s·u). All in voxel space.
// Thread safety: plain values; CameraRays is immutable after construction.
#pragma once

#include <string>
#include <string_view>

#include "render/vec3.h"
#include "voxstore/status.h"
#include "voxstore/volume_info.h"

namespace voxstore::render {

struct Camera {
  Vec3 eye, center, up{0, 0, 1};
  double fovy_deg = 30;
  int width = 512, height = 512;
};

// Checks that eye != center, up is not parallel to the view direction, 0 < fovy < 180 and the
// size is 1..32768 per side; the message names `what`.
Status ValidateCamera(const Camera& camera, const std::string& what);

// Parses {"eye":[x,y,z], "center":[x,y,z], "up":[x,y,z], "fovy_deg":f, "width":w, "height":h};
// errors are one line naming `what` (the file) and the field.
Result<Camera> ParseCameraJson(std::string_view json, const std::string& what);
std::string CameraToJson(const Camera& camera);

// §5.6: Far shows the whole volume (its bounding sphere fits the smaller field of view, fovy 30°);
// Close keeps the far eye and narrows the field of view to a quarter of its tangent, a 16:1 zoom
// in screen area on the volume's centre.
enum class ViewKind { kFar, kClose };
Result<ViewKind> ParseViewKind(std::string_view name);
// The eye looks at the volume's centre from zenith angle phi and azimuth theta (degrees):
// direction (sin φ cos θ, sin φ sin θ, cos φ); up is +z (+y when looking along z).
Camera MakeViewCamera(ViewKind kind, double phi_deg, double theta_deg, const Dims& dims, int width, int height);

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
