// The built-in transfer functions (render/README.md, "Presets"), kept as the JSON a user would
// write, so that they go through the same parser.
#include <array>
#include <nlohmann/json.hpp>
#include <utility>

#include "render/transfer_function.h"

namespace voxstore::render {
namespace {

struct Preset {
  const char* name;
  bool hounsfield;  // values in HU, shifted by the volume's HounsfieldOffset
  const char* json;
};

constexpr std::array<Preset, 3> kPresets = {{
    {"ct-bone", true, R"({"type":"1d","points":[
        [126, 0.9, 0.8, 0.65, 0.0], [376, 0.95, 0.9, 0.8, 0.25], [1176, 1.0, 1.0, 0.95, 0.6],
        [3071, 1.0, 1.0, 1.0, 0.8]]})"},
    {"ct-skin", true, R"({"type":"2d","widgets":[
        {"kind":"box", "value":[-324, 126], "gradient":[40, 1e9], "color":[0.95, 0.75, 0.62], "opacity":0.08},
        {"kind":"gaussian", "center":[676, 300], "width":[350, 250], "color":[1.0, 0.98, 0.92], "opacity":0.5}]})"},
    {"rmi", false, R"({"type":"2d","widgets":[
        {"kind":"gaussian", "center":[128, 40], "width":[45, 30], "color":[1.0, 0.55, 0.15], "opacity":0.35},
        {"kind":"box", "value":[200, 255], "gradient":[0, 1e9], "color":[0.2, 0.4, 1.0], "opacity":0.004}]})"},
}};

// The preset's JSON with every value coordinate (1D points, 2D widgets' value ranges and centres)
// moved by `offset`; gradients and widths are differences and stay.
std::string ShiftValues(const char* json, double offset) {
  nlohmann::json j = nlohmann::json::parse(json);
  if (j.contains("points")) {
    for (auto& point : j["points"]) point[0] = point[0].get<double>() + offset;
  }
  if (j.contains("widgets")) {
    for (auto& widget : j["widgets"]) {
      if (widget.contains("value")) {
        for (auto& v : widget["value"]) v = v.get<double>() + offset;
      }
      if (widget.contains("center")) widget["center"][0] = widget["center"][0].get<double>() + offset;
    }
  }
  return j.dump();
}

}  // namespace

std::vector<std::string> TransferFunctionPresetNames() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.name);
  return names;
}

Result<TransferFunction> PresetTransferFunction(std::string_view name, double hounsfield_offset) {
  std::string known;
  for (const Preset& p : kPresets) {
    const std::string what = std::string("preset:") + p.name;
    if (name == p.name) return ParseTransferFunctionJson(p.hounsfield ? ShiftValues(p.json, hounsfield_offset) : p.json, what);
    known += (known.empty() ? "" : ", ") + std::string(p.name);
  }
  return Status::NotFound("preset:" + std::string(name) + ": unknown transfer function preset (known: " + known +
                          ")");
}

}  // namespace voxstore::render
