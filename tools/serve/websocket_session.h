// The WebSocket of the page's interactive frames (/api/ws; docs/serve_api.md): the page sends
// render requests as JSON text messages as the camera moves; the server answers each with a
// binary message (4-byte little-endian length, the frame's JSON header, the image's bytes) or a
// text {"error": ...}. A newer request supersedes the client's unfinished frame, and a frame
// finished while an older one is still being sent replaces any other waiting to go out.
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/http.hpp>
#include <cstdint>

#include "tools/serve/serve_state.h"

namespace voxstore::tools::serve {

void StartWebSocketSession(boost::asio::ip::tcp::socket socket,
                           boost::beast::http::request<boost::beast::http::string_body> upgrade, ServeState& state,
                           uint64_t client);

}  // namespace voxstore::tools::serve
