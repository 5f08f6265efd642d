// One HTTP connection of the server (Boost.Beast, asynchronous): reads requests with bounded
// header and body sizes and an idle timeout, hands each to Route and writes its reply; a
// WebSocket upgrade on /api/ws becomes a WebSocketSession. A client that sends nothing, or too
// slowly, is dropped after the timeout without holding up anyone else.
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <cstdint>

#include "tools/serve/serve_state.h"

namespace voxstore::tools::serve {

// Starts serving `socket`; the session keeps itself alive until the connection ends.
void StartHttpSession(boost::asio::ip::tcp::socket socket, ServeState& state, uint64_t client);

}  // namespace voxstore::tools::serve
