#include "tools/serve/websocket_session.h"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tools/serve/api_handlers.h"

namespace voxstore::tools::serve {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
namespace websocket = beast::websocket;

namespace {

class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(net::ip::tcp::socket socket, ServeState& state, uint64_t client)
      : ws_(std::move(socket)), state_(state), slot_(state), client_(client) {}

  void Start(http::request<http::string_body> upgrade) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(state_.options().body_limit);
    ws_.async_accept(upgrade, [self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->Read();
    });
  }

 private:
  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec) return;  // closed, timed out or oversized: the session ends
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    Handle(text);
    Read();
  }

  // {"store": NAME, "timestep": T, "seq": N, ...the render request's fields}.
  void Handle(const std::string& request_text) {
    const nlohmann::json j = nlohmann::json::parse(request_text, nullptr, false);
    int64_t seq = 0;
    if (!j.is_discarded() && j.is_object() && j.contains("seq") && j["seq"].is_number_integer()) seq = j["seq"].get<int64_t>();
    auto fail = [&](const std::string& message) {
      Send(std::make_shared<std::string>(ErrorJson(message, seq)), true);
    };
    if (j.is_discarded() || !j.is_object()) return fail("message: expected a JSON object");
    if (!j.contains("store") || !j["store"].is_string()) return fail("store: expected a store's name");
    if (!j.contains("timestep") || !j["timestep"].is_number_integer()) return fail("timestep: expected an integer");
    const ServedStore* store = state_.Find(j["store"].get<std::string>());
    if (!store) return fail("no store named '" + j["store"].get<std::string>().substr(0, 80) + "'");
    auto renderer = state_.renderers().Get(store->name, *store->store, j["timestep"].get<int64_t>());
    if (!renderer.ok()) return fail(renderer.status().message());
    auto request = ParseRenderRequest(j, (*renderer)->info().dims, (*renderer)->info().type, state_.options().max_image_side);
    if (!request.ok()) return fail(request.status().message());
    auto self = shared_from_this();
    SubmitFrame(state_, client_, *renderer, std::move(*request), [self, seq](Result<RenderedFrame> frame) {
      if (!frame.ok() && frame.status().code() == Status::Code::kCancelled) return;  // superseded: nothing to send
      std::shared_ptr<std::string> message;
      bool text = false;
      if (!frame.ok()) {
        message = std::make_shared<std::string>(ErrorJson(frame.status().message(), seq));
        text = true;
      } else {
        const std::string header = nlohmann::json{{"seq", seq},
                                                  {"content_type", frame->image.content_type},
                                                  {"stats", nlohmann::json::parse(frame->stats_json)}}
                                       .dump();
        message = std::make_shared<std::string>();
        const uint32_t n = static_cast<uint32_t>(header.size());
        for (int b = 0; b < 4; ++b) message->push_back(static_cast<char>((n >> (8 * b)) & 0xff));
        *message += header;
        *message += frame->image.bytes;
      }
      net::post(self->ws_.get_executor(), [self, message, text] { self->Send(message, text); });
    });
  }

  // On the session's strand. One message in flight; of those waiting, only the newest is kept.
  void Send(std::shared_ptr<std::string> message, bool text) {
    if (writing_) {
      if (next_) ++state_.dropped_frames;
      next_ = std::move(message);
      next_text_ = text;
      return;
    }
    writing_ = true;
    ws_.text(text);
    ws_.async_write(net::buffer(*message), [self = shared_from_this(), message](beast::error_code ec, size_t) {
      self->writing_ = false;
      if (ec || !self->next_) return;
      self->Send(std::exchange(self->next_, nullptr), self->next_text_);
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  ServeState& state_;
  ConnectionSlot slot_;
  const uint64_t client_;
  bool writing_ = false;
  std::shared_ptr<std::string> next_;
  bool next_text_ = false;
};

}  // namespace

void StartWebSocketSession(net::ip::tcp::socket socket, http::request<http::string_body> upgrade, ServeState& state,
                           uint64_t client) {
  std::make_shared<WebSocketSession>(std::move(socket), state, client)->Start(std::move(upgrade));
}

}  // namespace voxstore::tools::serve
