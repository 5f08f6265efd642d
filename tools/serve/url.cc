#include "tools/serve/url.h"

namespace voxstore::tools::serve {

namespace {

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Result<std::string> PercentDecode(std::string_view text, bool plus_is_space) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%') {
      if (i + 2 >= text.size()) return Status::InvalidArgument("bad %-escape");
      const int hi = HexDigit(text[i + 1]), lo = HexDigit(text[i + 2]);
      if (hi < 0 || lo < 0) return Status::InvalidArgument("bad %-escape");
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      out += plus_is_space && text[i] == '+' ? ' ' : text[i];
    }
  }
  return out;
}

Result<Target> ParseTarget(std::string_view target) {
  if (target.empty() || target[0] != '/') return Status::InvalidArgument("request target: expected an absolute path");
  const size_t question = target.find('?');
  const std::string_view path = target.substr(0, question);
  Target t;
  size_t at = 1;
  while (at <= path.size()) {
    const size_t slash = std::min(path.find('/', at), path.size());
    const std::string_view raw = path.substr(at, slash - at);
    at = slash + 1;
    if (raw.empty()) {
      if (slash == path.size()) break;  // a trailing '/'
      return Status::InvalidArgument("request path: empty segment");
    }
    auto segment = PercentDecode(raw, false);
    if (!segment.ok()) return Status::InvalidArgument("request path: bad %-escape");
    if (*segment == "." || *segment == "..") return Status::InvalidArgument("request path: traversal refused");
    for (char c : *segment) {
      if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        return Status::InvalidArgument("request path: refused character");
      }
    }
    t.segments.push_back(std::move(*segment));
  }
  if (question == std::string_view::npos) return t;
  std::string_view query = target.substr(question + 1);
  while (!query.empty()) {
    const size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
    if (pair.empty()) continue;
    const size_t eq = pair.find('=');
    auto key = PercentDecode(pair.substr(0, eq), true);
    auto value = PercentDecode(eq == std::string_view::npos ? std::string_view() : pair.substr(eq + 1), true);
    if (!key.ok() || !value.ok()) return Status::InvalidArgument("request query: bad %-escape");
    t.query[*key] = *value;
  }
  return t;
}

}  // namespace voxstore::tools::serve
