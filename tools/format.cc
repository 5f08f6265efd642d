#include "tools/format.h"

#include <cstdio>

namespace voxstore::tools {

std::string FormatFixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string FormatBytes(uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  if (bytes < 1000) return std::to_string(bytes) + " B";
  if (b < 1e6) return FormatFixed(b / 1e3, 1) + " KB";
  if (b < 1e9) return FormatFixed(b / 1e6, 1) + " MB";
  return FormatFixed(b / 1e9, 2) + " GB";
}

std::string FormatSeconds(double seconds) {
  if (seconds < 0.1) return FormatFixed(seconds * 1e3, 1) + " ms";
  return FormatFixed(seconds, 2) + " s";
}

}  // namespace voxstore::tools
