// Request targets: the path split into decoded segments and the query's parameters. A path that
// could name anything outside the server's own routes — a "." or ".." segment (also as %2e),
// an encoded '/' or '\\', a NUL or a control character — is refused, never normalised.
// Thread safety: pure functions.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/status.h"

namespace voxstore::tools::serve {

struct Target {
  std::vector<std::string> segments;  // "/api/stores/x" → {"api", "stores", "x"}; "/" → {}
  std::map<std::string, std::string> query;
};

// kInvalidArgument with one line for a malformed or refused target.
Result<Target> ParseTarget(std::string_view target);

// "%41+b" → "A b" (with plus_is_space, for query values); kInvalidArgument on a bad escape.
Result<std::string> PercentDecode(std::string_view text, bool plus_is_space);

}  // namespace voxstore::tools::serve
