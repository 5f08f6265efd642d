#include "tools/serve/render_request.h"

#include <cmath>

namespace voxstore::tools::serve {

namespace {

// The field's value when present and of the right type; one line naming it otherwise.
template <typename T>
Result<T> Field(const nlohmann::json& j, const char* name, T fallback) {
  if (!j.contains(name)) return fallback;
  const nlohmann::json& v = j[name];
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) return Status::InvalidArgument(std::string(name) + ": expected true or false");
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) return Status::InvalidArgument(std::string(name) + ": expected a string");
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) return Status::InvalidArgument(std::string(name) + ": expected an integer");
    const int64_t n = v.get<int64_t>();
    if (n < -1000000000 || n > 1000000000) return Status::InvalidArgument(std::string(name) + ": out of range");
  } else {
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      return Status::InvalidArgument(std::string(name) + ": expected a finite number");
    }
  }
  return v.get<T>();
}

Status InRange(const char* name, double v, double lo, double hi) {
  if (v >= lo && v <= hi) return Status::Ok();
  char line[160];
  std::snprintf(line, sizeof line, "%s %g: expected %g..%g", name, v, lo, hi);
  return Status::InvalidArgument(line);
}

Result<Camera> ParseCamera(const nlohmann::json& j, const Dims& dims, int max_side) {
  Camera camera;
  if (j.contains("camera")) {
    if (!j["camera"].is_object()) return Status::InvalidArgument("camera: expected an object");
    VOXSTORE_ASSIGN_OR_RETURN(camera, ParseCameraJson(j["camera"].dump(), "camera"));
  } else {
    VOXSTORE_ASSIGN_OR_RETURN(std::string view, Field<std::string>(j, "view", "far"));
    VOXSTORE_ASSIGN_OR_RETURN(ViewKind kind, ParseViewKind(view));
    VOXSTORE_ASSIGN_OR_RETURN(double phi, Field<double>(j, "phi", 45));
    VOXSTORE_ASSIGN_OR_RETURN(double theta, Field<double>(j, "theta", 22.5));
    camera = MakeViewCamera(kind, phi, theta, dims, 512, 512);
  }
  VOXSTORE_ASSIGN_OR_RETURN(camera.width, Field<int>(j, "width", camera.width));
  VOXSTORE_ASSIGN_OR_RETURN(camera.height, Field<int>(j, "height", camera.height));
  VOXSTORE_RETURN_IF_ERROR(InRange("width", camera.width, 1, max_side));
  VOXSTORE_RETURN_IF_ERROR(InRange("height", camera.height, 1, max_side));
  VOXSTORE_RETURN_IF_ERROR(ValidateCamera(camera, "camera"));
  return camera;
}

// A preset (for samples of `type`: the CT presets are in HU) or a transfer function object.
Result<TransferFunction> ParseTransferFunction(const nlohmann::json& j, ScalarType type) {
  if (!j.contains("tf")) return Status::InvalidArgument("tf: required with mode dvr (a preset name or a transfer function object)");
  const nlohmann::json& tf = j["tf"];
  if (tf.is_string()) return TransferFunction::Preset(tf.get<std::string>(), type);
  if (tf.is_object()) return TransferFunction::FromJson(tf.dump(), "tf");
  return Status::InvalidArgument("tf: expected a preset name or a transfer function object");
}

Result<int> ParseBlock(const nlohmann::json& j) {
  VOXSTORE_ASSIGN_OR_RETURN(int block, Field<int>(j, "block", 0));
  if (block != 0 && block != 4 && block != 8) return Status::InvalidArgument("block: expected 0 (auto), 4 or 8");
  return block;
}

}  // namespace

Result<RenderRequest> ParseRenderRequest(const nlohmann::json& j, const Dims& dims, ScalarType type, int max_side) {
  if (!j.is_object()) return Status::InvalidArgument("request: expected a JSON object");
  RenderRequest r;
  VOXSTORE_ASSIGN_OR_RETURN(r.camera, ParseCamera(j, dims, max_side));
  VOXSTORE_ASSIGN_OR_RETURN(std::string mode, Field<std::string>(j, "mode", "iso"));
  if (mode != "iso" && mode != "dvr") return Status::InvalidArgument("mode '" + mode + "': expected iso or dvr");
  r.dvr = mode == "dvr";
  VOXSTORE_ASSIGN_OR_RETURN(int k, Field<int>(j, "k", r.dvr ? 55 : 22));
  VOXSTORE_RETURN_IF_ERROR(InRange("k", k, 0, 1024));
  VOXSTORE_ASSIGN_OR_RETURN(int block, ParseBlock(j));
  if (r.dvr) {
    VOXSTORE_ASSIGN_OR_RETURN(r.tf, ParseTransferFunction(j, type));
    DvrOptions& d = r.dvr_options;
    d.k = k;
    d.block_size = block;
    VOXSTORE_ASSIGN_OR_RETURN(d.step, Field<double>(j, "step", d.step));
    VOXSTORE_RETURN_IF_ERROR(InRange("step", d.step, 0.05, 64));
    VOXSTORE_ASSIGN_OR_RETURN(d.ert, Field<double>(j, "ert", d.ert));
    VOXSTORE_RETURN_IF_ERROR(InRange("ert", d.ert, 0.01, 1));
    VOXSTORE_ASSIGN_OR_RETURN(d.epsilon, Field<double>(j, "epsilon", d.epsilon));
    VOXSTORE_RETURN_IF_ERROR(InRange("epsilon", d.epsilon, 0, 0.99));
    VOXSTORE_ASSIGN_OR_RETURN(d.preintegrate, Field<bool>(j, "preintegrate", false));
    VOXSTORE_ASSIGN_OR_RETURN(d.shading, Field<bool>(j, "shading", false));
  } else {
    if (!j.contains("iso")) return Status::InvalidArgument("iso: required with mode iso");
    VOXSTORE_ASSIGN_OR_RETURN(r.iso.iso, Field<double>(j, "iso", 0));
    VOXSTORE_RETURN_IF_ERROR(ValidateIsovalue(r.iso.iso, type));
    r.iso.k = k;
    r.iso.block_size = block;
  }
  VOXSTORE_ASSIGN_OR_RETURN(r.format, Field<std::string>(j, "format", "auto"));
  if (r.format != "auto" && r.format != "png" && r.format != "jpeg" && r.format != "exr") {
    return Status::InvalidArgument("format '" + r.format + "': expected auto, png, jpeg or exr");
  }
  VOXSTORE_ASSIGN_OR_RETURN(r.quality, Field<int>(j, "quality", 80));
  VOXSTORE_RETURN_IF_ERROR(InRange("quality", r.quality, 1, 100));
  return r;
}

Result<Frame> RenderRequested(Renderer& renderer, const RenderRequest& r, Progress* progress) {
  if (r.dvr) return renderer.RenderDvr(r.camera, *r.tf, r.dvr_options, progress);
  return renderer.RenderIsosurface(r.camera, r.iso, progress);
}

}  // namespace voxstore::tools::serve
