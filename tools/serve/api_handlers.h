// The JSON API's handlers (docs/serve_api.md), one per endpoint under /api/. Each answers through
// `reply` exactly once: at once for what is cheap (lists, descriptions, histograms, slices), from
// the render pool for frames, from a query thread for meshes.
// Thread safety: called on any connection's thread; ServeState is shared.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "tools/serve/api.h"
#include "tools/serve/image_encoding.h"
#include "tools/serve/render_request.h"
#include "tools/serve/serve_state.h"
#include "tools/serve/url.h"

namespace voxstore::tools::serve {

// Handles a request whose path starts with /api (segments[0] == "api").
void HandleApi(const ApiRequest& request, const Target& target, ServeState& state, const Reply& reply);

struct RenderedFrame {
  EncodedImage image;
  std::string stats_json;  // FrameStatsToJson's keys, with seconds.queue and seconds.encode
};

// Queues `request`'s frame on the render pool as `client`'s newest; `done` gets the encoded frame,
// or kCancelled when a newer request of the client superseded it, or the renderer's error.
void SubmitFrame(ServeState& state, uint64_t client, std::shared_ptr<Renderer> renderer, RenderRequest request,
                 std::function<void(Result<RenderedFrame>)> done);

// The status a library error is answered with: 404 for kNotFound, 400 for a bad argument, 500 else.
unsigned HttpStatusOf(const Status& status);

}  // namespace voxstore::tools::serve
