// Server: `voxstore serve`'s listening socket and its I/O threads (Boost.Asio). Start opens the
// stores, binds host:port (port 0: any free one) and accepts connections until Stop or destruction;
// each connection is an HttpSession (session.h).
// Thread safety: Start, port and Stop from one thread; the server's own threads do the rest.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "tools/serve/serve_state.h"

namespace voxstore::tools::serve {

class Server {
 public:
  // kInvalidArgument for a non-loopback host without a token; one line for a store that does not
  // open or an address that cannot be bound.
  static Result<std::unique_ptr<Server>> Start(const ServeOptions& options);
  virtual ~Server() = default;

  virtual uint16_t port() const = 0;
  virtual ServeState& state() = 0;
  // Stops accepting, ends every connection and joins the threads. Idempotent.
  virtual void Stop() = 0;
};

// Whether `host` is a loopback address ("localhost", 127.0.0.0/8, ::1).
bool IsLoopbackHost(const std::string& host);

}  // namespace voxstore::tools::serve
