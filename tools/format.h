// Human-readable formatting of figures for subcommand output.
#pragma once

#include <cstdint>
#include <string>

namespace voxstore::tools {

// "812 B", "6.0 KB", "22.6 MB", "7.50 GB" (decimal units, as the dissertation's tables).
std::string FormatBytes(uint64_t bytes);
// "0.42 s", "3 ms".
std::string FormatSeconds(double seconds);
// value with `digits` decimals.
std::string FormatFixed(double value, int digits);

}  // namespace voxstore::tools
