// The server's requests and responses as the router sees them, apart from HTTP and sockets: what
// session.cc makes of a parsed Beast request, and what it writes back.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace voxstore::tools::serve {

struct ApiRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // path and query, as sent
  std::string authorization, cookie;
  std::string body;
  uint64_t client = 0;  // whose frames supersede each other (a connection, or X-Voxstore-Client)
};

struct ApiResponse {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  // When set, the body is this file's bytes, streamed from disk; the session removes it once open.
  std::string file;
};

// Called exactly once per request, from any thread.
using Reply = std::function<void(ApiResponse)>;

// {"error": "message"} (DESIGN.md, "Server conventions"), with "seq" when given (WebSocket);
// bytes of `message` that are not UTF-8 become U+FFFD.
std::string ErrorJson(std::string_view message, std::optional<int64_t> seq = std::nullopt);
// `status` with ErrorJson(message).
ApiResponse JsonError(unsigned status, std::string_view message);
ApiResponse JsonResponse(std::string json);

}  // namespace voxstore::tools::serve
