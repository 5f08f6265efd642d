#include "storage/sources/number_pattern.h"

#include <cctype>
#include <charconv>
#include <string_view>

namespace voxstore {

std::string NumberPattern::Format(int64_t n) const {
  std::string digits = std::to_string(n);
  if (digits.size() < width) digits.insert(0, width - digits.size(), zero_pad ? '0' : ' ');
  return prefix + digits + suffix;
}

std::optional<int64_t> NumberPattern::Match(const std::string& name) const {
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return std::nullopt;
  }
  std::string_view middle(name.data() + prefix.size(), name.size() - prefix.size() - suffix.size());
  while (!middle.empty() && middle.front() == ' ') middle.remove_prefix(1);
  int64_t n = 0;
  auto [end, ec] = std::from_chars(middle.data(), middle.data() + middle.size(), n);
  if (ec != std::errc() || end != middle.data() + middle.size() || n < 0 || Format(n) != name)
    return std::nullopt;
  return n;
}

bool HasConversion(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') continue;
    if (i + 1 < text.size() && text[i + 1] == '%') {
      ++i;
      continue;
    }
    return true;
  }
  return false;
}

Result<NumberPattern> ParseNumberPattern(const std::string& pattern, const std::string& what,
                                         const std::string& example) {
  const auto bad = [&] {
    return Status::InvalidArgument(what + " '" + pattern +
                                   "': expected one integer conversion such as %d or %03d (e.g. " + example +
                                   ")");
  };
  NumberPattern out;
  bool seen = false;
  for (size_t i = 0; i < pattern.size(); ++i) {
    std::string& text = seen ? out.suffix : out.prefix;
    if (pattern[i] != '%') {
      text += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      text += '%';
      ++i;
      continue;
    }
    if (seen) return bad();
    seen = true;
    ++i;
    if (i < pattern.size() && pattern[i] == '0') {
      out.zero_pad = true;
      ++i;
    }
    while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i]))) {
      out.width = out.width * 10 + static_cast<size_t>(pattern[i] - '0');
      if (out.width > 32) return bad();
      ++i;
    }
    if (i == pattern.size() || (pattern[i] != 'd' && pattern[i] != 'i' && pattern[i] != 'u')) return bad();
  }
  if (!seen) return bad();
  return out;
}

}  // namespace voxstore
