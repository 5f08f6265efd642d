#include "tools/serve/token.h"

#include <random>

namespace voxstore::tools::serve {

std::string RandomToken() {
  std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 32; ++i) token += kHex[device() & 15];
  return token;
}

bool TokensEqual(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string RequestToken(std::string_view authorization, std::string_view query_token, std::string_view cookie) {
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.substr(0, kBearer.size()) == kBearer) return std::string(authorization.substr(kBearer.size()));
  if (!query_token.empty()) return std::string(query_token);
  constexpr std::string_view kCookie = "voxstore_token=";
  for (size_t at = cookie.find(kCookie); at != std::string_view::npos; at = cookie.find(kCookie, at + 1)) {
    if (at != 0 && cookie[at - 1] != ' ' && cookie[at - 1] != ';') continue;
    const std::string_view rest = cookie.substr(at + kCookie.size());
    return std::string(rest.substr(0, rest.find(';')));
  }
  return {};
}

}  // namespace voxstore::tools::serve
