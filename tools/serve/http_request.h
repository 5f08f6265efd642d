// From Beast's parsed request to the router's ApiRequest, and the parser's bounds: what
// session.cc does with the bytes of a connection, shared with the fuzz target.
#pragma once

#include <boost/beast/http.hpp>
#include <cstdint>

#include "tools/serve/api.h"
#include "tools/serve/serve_state.h"

namespace voxstore::tools::serve {

using HttpRequest = boost::beast::http::request<boost::beast::http::string_body>;
using HttpRequestParser = boost::beast::http::request_parser<boost::beast::http::string_body>;

// The server's header and body limits on `parser`.
void BoundParser(HttpRequestParser& parser, const ServeOptions& options);

// The fields the router reads. `connection` is the client unless the request names its own with
// X-Voxstore-Client (hashed into the upper half of the id space, apart from connection numbers).
ApiRequest ToApiRequest(HttpRequest& request, uint64_t connection);

}  // namespace voxstore::tools::serve
