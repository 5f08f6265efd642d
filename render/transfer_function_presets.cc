// The built-in transfer functions (render/README.md, "Presets"), kept as the JSON a user would
// write, so that they go through the same parser.
#include <array>
#include <utility>

#include "render/transfer_function.h"

namespace voxstore::render {
namespace {

// CT values are HU + 1024 (air 0, water 1024), as in the Visible Human CT volumes.
constexpr std::array<std::pair<const char*, const char*>, 3> kPresets = {{
    {"ct-bone", R"({"type":"1d","points":[
        [1150, 0.9, 0.8, 0.65, 0.0], [1400, 0.95, 0.9, 0.8, 0.25], [2200, 1.0, 1.0, 0.95, 0.6],
        [4095, 1.0, 1.0, 1.0, 0.8]]})"},
    {"ct-skin", R"({"type":"2d","widgets":[
        {"kind":"box", "value":[700, 1150], "gradient":[40, 1e9], "color":[0.95, 0.75, 0.62], "opacity":0.08},
        {"kind":"gaussian", "center":[1700, 300], "width":[350, 250], "color":[1.0, 0.98, 0.92], "opacity":0.5}]})"},
    {"rmi", R"({"type":"2d","widgets":[
        {"kind":"gaussian", "center":[128, 40], "width":[45, 30], "color":[1.0, 0.55, 0.15], "opacity":0.35},
        {"kind":"box", "value":[200, 255], "gradient":[0, 1e9], "color":[0.2, 0.4, 1.0], "opacity":0.004}]})"},
}};

}  // namespace

std::vector<std::string> TransferFunctionPresetNames() {
  std::vector<std::string> names;
  for (const auto& p : kPresets) names.emplace_back(p.first);
  return names;
}

Result<TransferFunction> PresetTransferFunction(std::string_view name) {
  std::string known;
  for (const auto& [preset, json] : kPresets) {
    if (name == preset) return ParseTransferFunctionJson(json, std::string("preset:") + preset);
    known += (known.empty() ? "" : ", ") + std::string(preset);
  }
  return Status::NotFound("preset:" + std::string(name) + ": unknown transfer function preset (known: " + known +
                          ")");
}

}  // namespace voxstore::render
