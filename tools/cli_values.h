// Parsers for the values subcommands take on the command line (sizes, ranges). Each returns a
// one-line error naming the option and what was expected.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voxstore/status.h"

namespace voxstore::tools {

// "2G", "512M", "64k", "1GiB", "1000000" → bytes (binary multiples: k = 1024).
Result<uint64_t> ParseByteSize(const std::string& option, const std::string& text);

// "A:B" → {A, ..., B} (inclusive) or "A" → {A}; A <= B, both >= 0.
Result<std::vector<int64_t>> ParseIntRange(const std::string& option, const std::string& text);

// "A:B:STEP" → A, A+STEP, ... <= B (STEP > 0), or "X" → {X}; "a,b,c" lists are accepted too.
// NaN and infinities are rejected.
Result<std::vector<double>> ParseValueSweep(const std::string& option, const std::string& text);

}  // namespace voxstore::tools
