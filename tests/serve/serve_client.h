// A small synchronous Beast client for the server tests: one request per connection, or raw bytes.
#pragma once

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <map>
#include <string>

namespace voxstore::serve_test {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

struct Reply {
  unsigned status = 0;
  std::string body;
  std::map<std::string, std::string> headers;
  std::string header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
};

inline tcp::socket Connect(uint16_t port, net::io_context& io) {
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  return socket;
}

// Sends one request and reads the reply (status 0 when the server closed without one).
inline Reply Request(uint16_t port, http::verb method, const std::string& target, const std::string& body = "",
                     const std::map<std::string, std::string>& headers = {}) {
  net::io_context io;
  tcp::socket socket = Connect(port, io);
  http::request<http::string_body> req(method, target, 11);
  req.set(http::field::host, "127.0.0.1");
  for (const auto& [k, v] : headers) req.set(k, v);
  req.body() = body;
  req.prepare_payload();
  beast::error_code ec;
  http::write(socket, req, ec);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(uint64_t{1} << 30);
  parser.header_limit(64 << 10);
  http::read(socket, buffer, parser, ec);
  Reply r;
  if (ec) return r;
  auto res = parser.release();
  r.status = res.result_int();
  r.body = res.body();
  for (const auto& field : res) r.headers[std::string(field.name_string())] = std::string(field.value());
  return r;
}

inline Reply Get(uint16_t port, const std::string& target, const std::map<std::string, std::string>& headers = {}) {
  return Request(port, http::verb::get, target, "", headers);
}

inline Reply Post(uint16_t port, const std::string& target, const std::string& body) {
  return Request(port, http::verb::post, target, body, {{"Content-Type", "application/json"}});
}

}  // namespace voxstore::serve_test
