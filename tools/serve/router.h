// Route: everything the server does with one request, apart from sockets — the token check, the
// target's parse (traversal refused), the embedded page's files and the JSON API. session.cc calls
// it for every HTTP request, and the fuzz target on raw request bytes.
// Thread safety: reentrant; ServeState is shared.
#pragma once

#include "tools/serve/api.h"
#include "tools/serve/serve_state.h"

namespace voxstore::tools::serve {

void Route(const ApiRequest& request, ServeState& state, const Reply& reply);

// Whether `request` carries the server's token (always true when it has none).
bool Authorized(const ApiRequest& request, const ServeState& state);

}  // namespace voxstore::tools::serve
