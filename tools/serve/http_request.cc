#include "tools/serve/http_request.h"

#include <functional>
#include <string_view>

namespace voxstore::tools::serve {

namespace http = boost::beast::http;

void BoundParser(HttpRequestParser& parser, const ServeOptions& options) {
  parser.header_limit(static_cast<uint32_t>(options.header_limit));
  parser.body_limit(options.body_limit);
}

ApiRequest ToApiRequest(HttpRequest& req, uint64_t connection) {
  uint64_t client = connection;
  if (auto it = req.find("X-Voxstore-Client"); it != req.end()) {
    client = std::hash<std::string_view>{}(std::string_view(it->value().data(), it->value().size())) | (uint64_t{1} << 63);
  }
  return ApiRequest{.method = std::string(req.method_string()),
                    .target = std::string(req.target()),
                    .authorization = std::string(req[http::field::authorization]),
                    .cookie = std::string(req[http::field::cookie]),
                    .body = std::move(req.body()),
                    .client = client};
}

}  // namespace voxstore::tools::serve
