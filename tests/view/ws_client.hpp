// Blocking HTTP and WebSocket clients for the view's tests (Boost.Beast), on 127.0.0.1 only.
// Every read has a deadline (SO_RCVTIMEO), so a test that waits for a frame that never comes
// fails instead of hanging.
#pragma once

#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/socket.h>
#include <sys/time.h>

#include "common/net/asio.hpp"

namespace gs::test {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

inline void set_receive_timeout(tcp::socket& s, std::chrono::milliseconds timeout) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  tv.tv_usec = static_cast<suseconds_t>((timeout.count() % 1000) * 1000);
  ::setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
}

/// One HTTP GET (or another method) to 127.0.0.1:port; returns status and body.
inline std::pair<int, std::string> http_request(unsigned short port, const std::string& target,
                                                http::verb verb = http::verb::get) {
  boost::asio::io_context io;
  tcp::socket s(io);
  s.connect(tcp::endpoint(boost::asio::ip::address_v4::loopback(), port));
  set_receive_timeout(s, std::chrono::milliseconds(5000));
  http::request<http::string_body> req(verb, target, 11);
  req.set(http::field::host, "127.0.0.1");
  req.keep_alive(false);
  http::write(s, req);
  beast::flat_buffer buf;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64u << 20);
  http::read(s, buf, parser);
  const auto& res = parser.get();
  return {static_cast<int>(res.result_int()), res.body()};
}

/// A WebSocket client with blocking reads that time out.
class WsClient {
 public:
  /// Connects to ws://127.0.0.1:port/target. A non-zero `receive_buffer` shrinks the socket's
  /// receive buffer first (a client that reads nothing then fills up quickly).
  explicit WsClient(unsigned short port, const std::string& target = "/ws", int receive_buffer = 0,
                    const std::string& host = "127.0.0.1")
      : ws_(io_) {
    auto& sock = ws_.next_layer();
    sock.open(tcp::v4());
    if (receive_buffer > 0) sock.set_option(boost::asio::socket_base::receive_buffer_size(receive_buffer));
    sock.connect(tcp::endpoint(boost::asio::ip::make_address(host), port));
    set_receive_timeout(sock, std::chrono::milliseconds(10000));
    ws_.read_message_max(64u << 20);
    ws_.handshake(host + ":" + std::to_string(port), target);
  }

  /// The next text message, or nullopt when none came within the socket's timeout or the
  /// connection closed.
  std::optional<std::string> read() {
    beast::flat_buffer buf;
    beast::error_code ec;
    ws_.read(buf, ec);
    if (ec) {
      error_ = ec.message();
      return std::nullopt;
    }
    return beast::buffers_to_string(buf.data());
  }

  /// Reads messages until one is a JSON object with "type" == `type` (others are counted in
  /// `skipped`); throws std::runtime_error when the connection ends first.
  nlohmann::json read_type(const std::string& type, int* skipped = nullptr) {
    for (;;) {
      auto text = read();
      if (!text) throw std::runtime_error("no '" + type + "' frame: " + error_);
      auto j = nlohmann::json::parse(*text, nullptr, false);
      if (j.is_object() && j.value("type", "") == type) return j;
      if (skipped) ++*skipped;
    }
  }

  void write(const std::string& text) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(text));
  }

  void set_timeout(std::chrono::milliseconds timeout) { set_receive_timeout(ws_.next_layer(), timeout); }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  boost::asio::io_context io_;
  websocket::stream<tcp::socket> ws_;
  std::string error_;
};

}  // namespace gs::test
