#include "tools/serve/server.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "tools/serve/session.h"

namespace voxstore::tools::serve {

namespace net = boost::asio;
using tcp = net::ip::tcp;

bool IsLoopbackHost(const std::string& host) {
  if (host == "localhost") return true;
  boost::system::error_code ec;
  const net::ip::address address = net::ip::make_address(host, ec);
  return !ec && address.is_loopback();
}

namespace {

class AsioServer final : public Server {
 public:
  explicit AsioServer(std::unique_ptr<ServeState> state)
      : state_(std::move(state)), io_(std::make_unique<net::io_context>()), acceptor_(std::in_place, *io_) {}
  ~AsioServer() override { Stop(); }

  Status Listen() {
    const ServeOptions& o = state_->options();
    boost::system::error_code ec;
    const net::ip::address address = net::ip::make_address(o.host == "localhost" ? "127.0.0.1" : o.host, ec);
    if (ec) return Status::InvalidArgument("--host " + o.host + ": not an IP address");
    const tcp::endpoint endpoint(address, o.port);
    std::string where = o.host + ":" + std::to_string(o.port);
    if (acceptor_->open(endpoint.protocol(), ec); ec) return Status::IOError(where + ": " + ec.message());
    acceptor_->set_option(net::socket_base::reuse_address(true), ec);
    if (acceptor_->bind(endpoint, ec); ec) return Status::IOError(where + ": " + ec.message());
    if (acceptor_->listen(net::socket_base::max_listen_connections, ec); ec) return Status::IOError(where + ": " + ec.message());
    port_ = acceptor_->local_endpoint().port();
    Accept();
    for (int i = 0; i < std::max(1, o.io_threads); ++i) threads_.emplace_back([this] { io_->run(); });
    return Status::Ok();
  }

  uint16_t port() const override { return port_; }
  ServeState& state() override { return *state_; }

  void Stop() override {
    if (stopped_) return;
    stopped_ = true;
    io_->stop();
    for (auto& t : threads_) t.join();
    acceptor_.reset();
    // No reply after this; those made so far wait on the stopped io_ with their sessions, which
    // refer to the state: they go with io_, then the state.
    state_->Shutdown();
    io_.reset();
    state_.reset();
  }

 private:
  void Accept() {
    acceptor_->async_accept(net::make_strand(*io_), [this](boost::system::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted || !acceptor_->is_open()) return;
      if (!ec && state_->connections.load() >= state_->options().max_connections) {
        ++state_->refused_connections;
        boost::system::error_code ignored;
        socket.close(ignored);
      } else if (!ec) {
        StartHttpSession(std::move(socket), *state_, ++connections_);
      }
      Accept();
    });
  }

  std::unique_ptr<ServeState> state_;
  std::unique_ptr<net::io_context> io_;
  std::optional<tcp::acceptor> acceptor_;
  std::vector<std::thread> threads_;
  uint16_t port_ = 0;
  uint64_t connections_ = 0;
  bool stopped_ = false;
};

}  // namespace

Result<std::unique_ptr<Server>> Server::Start(const ServeOptions& options) {
  if (!IsLoopbackHost(options.host) && options.token.empty()) {
    return Status::InvalidArgument("--host " + options.host + ": a non-loopback address needs a token");
  }
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<ServeState> state, ServeState::Open(options));
  auto server = std::make_unique<AsioServer>(std::move(state));
  VOXSTORE_RETURN_IF_ERROR(server->Listen());
  return std::unique_ptr<Server>(std::move(server));
}

}  // namespace voxstore::tools::serve
