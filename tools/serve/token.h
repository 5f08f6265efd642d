// The access token of `voxstore serve` (DESIGN.md, "Server conventions"): random, compared in
// constant time, accepted as ?token=, an Authorization: Bearer header or the cookie the server
// sets when a page is loaded with ?token=.
// Thread safety: plain functions.
#pragma once

#include <string>
#include <string_view>

namespace voxstore::tools::serve {

// 32 hex digits from the system's random device.
std::string RandomToken();

// a == b, in time that depends only on the lengths.
bool TokensEqual(std::string_view a, std::string_view b);

// The token a request carries: the Authorization: Bearer value, else the query's token=, else the
// voxstore_token cookie; empty when none.
std::string RequestToken(std::string_view authorization, std::string_view query_token, std::string_view cookie);

}  // namespace voxstore::tools::serve
