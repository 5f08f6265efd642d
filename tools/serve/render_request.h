// A render request of the JSON API (POST .../render and the WebSocket's messages): the camera, the
// mode and its options, the image format — parsed, bounded and validated before any work starts.
// The JSON form is in docs/serve_api.md.
// Thread safety: plain values and pure functions.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "voxstore/camera.h"
#include "voxstore/render.h"

namespace voxstore::tools::serve {

struct RenderRequest {
  Camera camera;
  bool dvr = false;
  IsosurfaceOptions iso;
  DvrOptions dvr_options;
  std::optional<TransferFunction> tf;  // DVR's
  std::string format = "auto";         // auto, png, jpeg, exr
  int quality = 80;                    // JPEG
};

// One-line kInvalidArgument naming the field for anything missing, mistyped or out of bounds
// (image sides above `max_side`, an isovalue outside `type`, ...). `dims` places the default view.
Result<RenderRequest> ParseRenderRequest(const nlohmann::json& j, const Dims& dims, ScalarType type, int max_side);

// Renders the request's frame; kCancelled when `progress` cancels it.
Result<Frame> RenderRequested(Renderer& renderer, const RenderRequest& request, Progress* progress);

}  // namespace voxstore::tools::serve
