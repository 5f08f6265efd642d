#include "tools/serve/session.h"

#include <unistd.h>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <memory>
#include <optional>

#include "tools/serve/http_request.h"
#include "tools/serve/router.h"
#include "tools/serve/websocket_session.h"

namespace voxstore::tools::serve {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;

namespace {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(net::ip::tcp::socket socket, ServeState& state, uint64_t client)
      : stream_(std::move(socket)), state_(state), slot_(state), client_(client) {}

  void Start() {
    net::dispatch(stream_.get_executor(), std::bind_front(&HttpSession::Read, shared_from_this()));
  }

 private:
  void Read() {
    parser_.emplace();
    BoundParser(*parser_, state_.options());
    stream_.expires_after(state_.options().idle_timeout);
    http::async_read(stream_, buffer_, *parser_, std::bind_front(&HttpSession::OnRead, shared_from_this()));
  }

  void OnRead(beast::error_code ec, size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == net::error::operation_aborted ||
        ec == net::error::connection_reset || ec == net::error::eof) {
      return Close();
    }
    if (ec == http::error::header_limit) return WriteAndClose(JsonError(431, "request header larger than the server's bound"));
    if (ec == http::error::body_limit) return WriteAndClose(JsonError(413, "request body larger than the server's bound"));
    if (ec) return WriteAndClose(JsonError(400, "malformed HTTP request: " + ec.message()));
    HttpRequest req = parser_->release();
    keep_alive_ = req.keep_alive();
    ApiRequest request = ToApiRequest(req, client_);
    if (beast::websocket::is_upgrade(req)) {
      if (!Authorized(request, state_)) return WriteAndClose(JsonError(401, "missing or wrong token"));
      if (request.target.rfind("/api/ws", 0) != 0) return WriteAndClose(JsonError(404, "WebSocket: only /api/ws"));
      stream_.expires_never();
      return StartWebSocketSession(stream_.release_socket(), std::move(req), state_, client_);
    }
    auto self = shared_from_this();
    Route(request, state_, [self](ApiResponse response) {
      net::post(self->stream_.get_executor(), [self, response = std::move(response)]() mutable {
        self->Write(std::move(response));
      });
    });
  }

  void WriteAndClose(ApiResponse response) {
    keep_alive_ = false;
    Write(std::move(response));
  }

  template <typename Body>
  void Finish(http::response<Body>& res, const ApiResponse& response) {
    res.set(http::field::server, "voxstore");
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    res.set(http::field::content_type, response.content_type);
    for (const auto& [name, value] : response.headers) res.set(name, value);
    res.keep_alive(keep_alive_);
    res.prepare_payload();
  }

  void Write(ApiResponse response) {
    stream_.expires_after(state_.options().write_timeout);
    if (!response.file.empty()) {
      auto res = std::make_shared<http::response<http::file_body>>();
      beast::error_code ec;
      res->body().open(response.file.c_str(), beast::file_mode::scan, ec);
      ::unlink(response.file.c_str());  // the open file streams on; nothing is left behind
      if (ec) return Write(JsonError(500, "mesh spool: " + ec.message()));
      res->result(response.status);
      Finish(*res, response);
      http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code e, size_t) { self->OnWrite(e); });
      return;
    }
    auto res = std::make_shared<http::response<http::string_body>>();
    res->result(response.status);
    res->body() = std::move(response.body);
    Finish(*res, response);
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code e, size_t) { self->OnWrite(e); });
  }

  void OnWrite(beast::error_code ec) {
    if (ec || !keep_alive_) return Close();
    Read();
  }

  void Close() {
    beast::error_code ec;
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
    stream_.socket().close(ec);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<HttpRequestParser> parser_;
  ServeState& state_;
  ConnectionSlot slot_;
  const uint64_t client_;
  bool keep_alive_ = true;
};

}  // namespace

void StartHttpSession(net::ip::tcp::socket socket, ServeState& state, uint64_t client) {
  std::make_shared<HttpSession>(std::move(socket), state, client)->Start();
}

}  // namespace voxstore::tools::serve
