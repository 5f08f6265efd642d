#include "tools/serve/router.h"

#include <nlohmann/json.hpp>

#include "tools/serve/api_handlers.h"
#include "tools/serve/assets.h"
#include "tools/serve/token.h"

namespace voxstore::tools::serve {

std::string ErrorJson(std::string_view message, std::optional<int64_t> seq) {
  nlohmann::json j = {{"error", message}};
  if (seq) j["seq"] = *seq;
  // Messages quote what the client sent, which need not be UTF-8: replace, never throw.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

ApiResponse JsonError(unsigned status, std::string_view message) {
  ApiResponse r;
  r.status = status;
  r.body = ErrorJson(message);
  return r;
}

ApiResponse JsonResponse(std::string json) {
  ApiResponse r;
  r.body = std::move(json);
  return r;
}

namespace {

std::string QueryToken(std::string_view target) {
  const size_t question = target.find('?');
  if (question == std::string_view::npos) return {};
  auto parsed = ParseTarget(std::string("/") += target.substr(question));
  if (!parsed.ok()) return {};
  auto it = parsed->query.find("token");
  return it == parsed->query.end() ? std::string() : it->second;
}

}  // namespace

bool Authorized(const ApiRequest& request, const ServeState& state) {
  const std::string& token = state.options().token;
  if (token.empty()) return true;
  return TokensEqual(RequestToken(request.authorization, QueryToken(request.target), request.cookie), token);
}

void Route(const ApiRequest& request, ServeState& state, const Reply& reply) {
  ++state.requests;
  const Reply counted = [&state, reply](ApiResponse r) {
    if (r.status >= 400) ++state.errors;
    reply(std::move(r));
  };
  if (!Authorized(request, state)) return counted(JsonError(401, "missing or wrong token (?token= or Authorization: Bearer)"));
  auto target = ParseTarget(request.target);
  if (!target.ok()) return counted(JsonError(400, target.status().message()));
  if (request.method != "GET" && request.method != "POST") return counted(JsonError(405, "method " + request.method + ": expected GET or POST"));
  if (!target->segments.empty() && target->segments[0] == "api") return HandleApi(request, *target, state, counted);
  if (request.method != "GET") return counted(JsonError(405, "method " + request.method + ": the page's files are GET only"));
  const Asset* asset = FindAsset(target->segments.empty() ? "index.html" : target->segments.size() == 1 ? target->segments[0] : "");
  if (!asset) return counted(JsonError(404, "no such page or endpoint: " + request.target.substr(0, 200)));
  ApiResponse r;
  r.content_type = std::string(asset->content_type);
  r.body = std::string(asset->bytes);
  // The page's own requests then carry the token as a cookie (as Jupyter does).
  if (!state.options().token.empty() && target->query.count("token")) {
    r.headers.emplace_back("Set-Cookie", "voxstore_token=" + state.options().token + "; Path=/; HttpOnly; SameSite=Strict");
  }
  counted(std::move(r));
}

}  // namespace voxstore::tools::serve
