// NumberPattern: a printf-style name with one integer conversion, %[0][width](d|i|u) ("%%" is a
// literal '%'), as slice stacks (`CThead.%d`) and time series (`run/step_%04d.nhdr`) name their
// files. Formats a number to a name and matches a name back to its number. A value type.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "voxstore/status.h"

namespace voxstore {

struct NumberPattern {
  std::string prefix;  // the text before the conversion ("%%" already turned into '%')
  std::string suffix;  // the text after it
  size_t width = 0;    // minimum digits, padded with '0' when zero_pad, else with spaces
  bool zero_pad = false;

  // printf(pattern, n) for n >= 0.
  std::string Format(int64_t n) const;
  // The number n >= 0 whose Format is exactly `name`, if any.
  std::optional<int64_t> Match(const std::string& name) const;
};

// True when `text` holds a '%' that is not part of "%%" (it is meant as a pattern).
bool HasConversion(const std::string& text);

// The pattern, or InvalidArgument "<what> '<pattern>': expected one integer conversion such as %d
// or %03d (e.g. <example>)" when it has none, several, or another conversion.
Result<NumberPattern> ParseNumberPattern(const std::string& pattern, const std::string& what,
                                         const std::string& example);

}  // namespace voxstore
