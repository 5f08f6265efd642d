#include "tools/cli_values.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace voxstore::tools {
namespace {

Status Bad(const std::string& option, const std::string& text, const std::string& expected) {
  return Status::InvalidArgument("--" + option + " '" + text + "': expected " + expected);
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*out);
}

bool ParseInt(const std::string& s, int64_t* out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size();
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      parts.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return parts;
}

}  // namespace

Result<uint64_t> ParseByteSize(const std::string& option, const std::string& text) {
  size_t digits = 0;
  while (digits < text.size() && (std::isdigit(static_cast<unsigned char>(text[digits])) || text[digits] == '.')) {
    ++digits;
  }
  double value = 0;
  if (!ParseDouble(text.substr(0, digits), &value)) return Bad(option, text, "a size like 512M or 2G");
  std::string unit = text.substr(digits);
  for (auto& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() > 1 && unit.back() == 'B') unit.pop_back();
  if (unit.size() > 1 && unit.back() == 'I') unit.pop_back();
  const std::string units = "KMGT";
  double scale = 1;
  if (unit.size() == 1 && units.find(unit[0]) != std::string::npos) {
    scale = std::pow(1024.0, static_cast<double>(units.find(unit[0]) + 1));
  } else if (!unit.empty()) {
    return Bad(option, text, "a size like 512M or 2G");
  }
  return static_cast<uint64_t>(value * scale);
}

Result<std::vector<int64_t>> ParseIntRange(const std::string& option, const std::string& text) {
  const auto parts = Split(text, ':');
  int64_t a = 0, b = 0;
  if (parts.size() > 2 || !ParseInt(parts[0], &a) || (parts.size() == 2 && !ParseInt(parts[1], &b))) {
    return Bad(option, text, "an integer or a range A:B");
  }
  if (parts.size() == 1) b = a;
  if (a < 0 || b < a) return Bad(option, text, "0 <= A <= B");
  std::vector<int64_t> out;
  for (int64_t v = a; v <= b; ++v) out.push_back(v);
  return out;
}

Result<std::vector<double>> ParseValueSweep(const std::string& option, const std::string& text) {
  std::vector<double> out;
  if (text.find(':') == std::string::npos) {
    for (const auto& part : Split(text, ',')) {
      double v = 0;
      if (!ParseDouble(part, &v)) return Bad(option, text, "a finite number, a list a,b,c or a sweep A:B:STEP");
      out.push_back(v);
    }
    return out;
  }
  const auto parts = Split(text, ':');
  double a = 0, b = 0, step = 0;
  if (parts.size() != 3 || !ParseDouble(parts[0], &a) || !ParseDouble(parts[1], &b) ||
      !ParseDouble(parts[2], &step) || step <= 0 || b < a) {
    return Bad(option, text, "a sweep A:B:STEP with A <= B and STEP > 0");
  }
  const int64_t n = static_cast<int64_t>(std::floor((b - a) / step + 1e-9)) + 1;
  if (n > 100000) return Bad(option, text, "at most 100000 values");
  for (int64_t i = 0; i < n; ++i) out.push_back(a + static_cast<double>(i) * step);
  return out;
}

}  // namespace voxstore::tools
