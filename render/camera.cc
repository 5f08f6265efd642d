#include "render/camera.h"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

namespace voxstore {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

Result<Vec3> ReadVec3(const nlohmann::json& j, const char* key, const std::string& what) {
  if (!j.contains(key)) return Status::InvalidArgument(what + ": missing \"" + key + "\"");
  const auto& v = j[key];
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
    return Status::InvalidArgument(what + ": \"" + key + "\" must be an array of 3 numbers");
  }
  return Vec3{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

}  // namespace

Status ValidateCamera(const Camera& c, const std::string& what) {
  const Vec3 f = c.center - c.eye;
  if (!(Length(f) > 0)) return Status::InvalidArgument(what + ": eye and center must differ");
  if (!(Length(Cross(f, c.up)) > 1e-9 * Length(f) * Length(c.up))) {
    return Status::InvalidArgument(what + ": up must not be parallel to center - eye");
  }
  if (!(c.fovy_deg > 0 && c.fovy_deg < 180)) {
    return Status::InvalidArgument(what + ": fovy_deg " + std::to_string(c.fovy_deg) + " must lie in (0, 180)");
  }
  if (c.width < 1 || c.height < 1 || c.width > 32768 || c.height > 32768) {
    return Status::InvalidArgument(what + ": image size " + std::to_string(c.width) + "x" +
                                   std::to_string(c.height) + " must be 1..32768 per side");
  }
  return Status::Ok();
}

Result<Camera> ParseCameraJson(std::string_view json, const std::string& what) {
  nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return Status::InvalidArgument(what + ": not a JSON object");
  Camera c;
  VOXSTORE_ASSIGN_OR_RETURN(c.eye, ReadVec3(j, "eye", what));
  VOXSTORE_ASSIGN_OR_RETURN(c.center, ReadVec3(j, "center", what));
  VOXSTORE_ASSIGN_OR_RETURN(c.up, ReadVec3(j, "up", what));
  for (const char* key : {"fovy_deg", "width", "height"}) {
    if (!j.contains(key) || !j[key].is_number()) {
      return Status::InvalidArgument(what + ": \"" + key + "\" must be a number");
    }
  }
  c.fovy_deg = j["fovy_deg"].get<double>();
  if (!j["width"].is_number_integer() || !j["height"].is_number_integer()) {
    return Status::InvalidArgument(what + ": \"width\" and \"height\" must be integers");
  }
  c.width = j["width"].get<int>();
  c.height = j["height"].get<int>();
  VOXSTORE_RETURN_IF_ERROR(ValidateCamera(c, what));
  return c;
}

std::string CameraToJson(const Camera& c) {
  nlohmann::json j;
  j["eye"] = {c.eye.x, c.eye.y, c.eye.z};
  j["center"] = {c.center.x, c.center.y, c.center.z};
  j["up"] = {c.up.x, c.up.y, c.up.z};
  j["fovy_deg"] = c.fovy_deg;
  j["width"] = c.width;
  j["height"] = c.height;
  return j.dump();
}

Result<ViewKind> ParseViewKind(std::string_view name) {
  if (name == "far") return ViewKind::kFar;
  if (name == "close") return ViewKind::kClose;
  return Status::InvalidArgument("view '" + std::string(name) + "': expected far or close");
}

Camera MakeViewCamera(ViewKind kind, double phi_deg, double theta_deg, const Dims& dims, int width, int height) {
  constexpr double kFarFovyDeg = 30;
  const Vec3 center{(dims.x - 1) / 2.0, (dims.y - 1) / 2.0, (dims.z - 1) / 2.0};
  const double radius = Length(center);
  const double phi = phi_deg * kDegree, theta = theta_deg * kDegree;
  const Vec3 dir{std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi)};
  const double tan_y = std::tan(kFarFovyDeg * kDegree / 2);
  const double tan_min = tan_y * std::min(1.0, static_cast<double>(width) / height);
  const double distance = radius / std::sin(std::atan(tan_min));
  Camera c;
  c.eye = center + dir * distance;
  c.center = center;
  c.up = std::abs(dir.z) > 0.999 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  c.fovy_deg = kind == ViewKind::kFar ? kFarFovyDeg : 2 * std::atan(tan_y / 4) / kDegree;
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace voxstore

namespace voxstore::render {

CameraRays::CameraRays(const Camera& camera) : camera_(camera) {
  f_ = Normalize(camera.center - camera.eye);
  r_ = Normalize(Cross(f_, camera.up));
  u_ = Cross(r_, f_);
  s_ = std::tan(camera.fovy_deg * kDegree / 2);
  aspect_ = static_cast<double>(camera.width) / camera.height;
}

Vec3 CameraRays::Direction(int i, int j) const {
  const double a = ((i + 0.5) / camera_.width * 2 - 1) * s_ * aspect_;
  const double b = (1 - (j + 0.5) / camera_.height * 2) * s_;
  return Normalize(f_ + r_ * a + u_ * b);
}

void CameraRays::Project(const Vec3& p, double* px, double* py, double* depth) const {
  const Vec3 q = p - camera_.eye;
  *depth = Dot(q, f_);
  const double a = Dot(q, r_) / (*depth * s_ * aspect_);
  const double b = Dot(q, u_) / (*depth * s_);
  *px = (a + 1) / 2 * camera_.width;
  *py = (1 - b) / 2 * camera_.height;
}

}  // namespace voxstore::render
