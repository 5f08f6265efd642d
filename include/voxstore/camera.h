// Camera: the perspective camera the renderers (voxstore/render.h) look through, in voxel space, and
// the far / close views of dissertation §5.6.
//
// With f = normalize(center − eye), r = normalize(f × up), u = r × f and s = tan(fovy/2), pixel
// (i, j) (column i, row j, row 0 at the top) shoots the ray from eye along
// normalize(f + ((i + ½)/w·2 − 1)·s·(w/h)·r + (1 − (j + ½)/h·2)·s·u). Voxel (x, y, z) is the point
// (x, y, z); the volume spans [0, dims − 1] per axis.
//
// JSON form (DESIGN.md, "Camera (JSON)"):
//   {"eye":[x,y,z], "center":[x,y,z], "up":[x,y,z], "fovy_deg":f, "width":w, "height":h}
// Errors are one line naming `what` (a file name, or "camera") and the field.
// Thread safety: plain values and pure functions.
#pragma once

#include <string>
#include <string_view>

#include "voxstore/status.h"
#include "voxstore/vec3.h"
#include "voxstore/volume_info.h"

namespace voxstore {

struct Camera {
  Vec3 eye, center, up{0, 0, 1};
  double fovy_deg = 30;  // vertical field of view
  int width = 512, height = 512;
};

// Checks that eye != center, up is not parallel to the view direction, 0 < fovy < 180 and the
// size is 1..32768 per side.
Status ValidateCamera(const Camera& camera, const std::string& what);

// Parses and validates the JSON form above.
Result<Camera> ParseCameraJson(std::string_view json, const std::string& what);
std::string CameraToJson(const Camera& camera);

// §5.6: kFar shows the whole volume (its bounding sphere fits the smaller field of view, fovy 30°);
// kClose keeps the far eye and narrows the field of view to a quarter of its tangent, a 16:1 zoom
// in screen area on the volume's centre.
enum class ViewKind { kFar, kClose };
// "far" or "close".
Result<ViewKind> ParseViewKind(std::string_view name);
// The eye looks at the volume's centre from zenith angle phi and azimuth theta (degrees):
// direction (sin φ cos θ, sin φ sin θ, cos φ); up is +z (+y when looking along z).
Camera MakeViewCamera(ViewKind kind, double phi_deg, double theta_deg, const Dims& dims, int width, int height);

}  // namespace voxstore
