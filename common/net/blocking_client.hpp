// A blocking, deadline-bound client of a length-prefixed TCP server: what the agent uses to talk
// to a simulator, and what a particle client uses to talk to its swap. Every call has a deadline;
// a server that closes, hangs or sends a bad frame ends the call with a NetError saying which.
#pragma once

#include "common/net/asio.hpp"
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "proto/framing.hpp"

namespace gs::net {

/// Why a blocking call failed.
class NetError : public std::runtime_error {
 public:
  enum class Kind { connect, timeout, closed, io, framing };
  NetError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  [[nodiscard]] Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// One connection. Not thread-safe; one owner.
class BlockingClient {
 public:
  using Duration = std::chrono::steady_clock::duration;

  /// Connects to host:port within `timeout`. Throws NetError(connect) naming the address.
  BlockingClient(const std::string& host, unsigned short port, Duration timeout,
                 std::size_t max_frame = proto::kDefaultMaxFrame);

  /// Sends one frame with `payload` within `timeout`. Throws NetError.
  void send(std::string_view payload, Duration timeout);

  /// Waits up to `timeout` for the next frame and returns its payload. Throws NetError:
  /// timeout (nothing complete in time), closed (the server closed), framing, io.
  [[nodiscard]] std::string receive(Duration timeout);

  /// Like receive, but returns nothing on timeout instead of throwing.
  [[nodiscard]] std::optional<std::string> try_receive(Duration timeout);

  /// Closes the connection (idempotent).
  void close();

  /// "host:port", for messages.
  [[nodiscard]] const std::string& address() const { return address_; }

 private:
  // runs the io_context until `done` or the deadline; cancels the socket on timeout
  bool run_until(const bool& done, Duration timeout);
  // takes the next complete frame out of the bytes buffered so far, if any
  std::optional<std::string> take_buffered();

  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  proto::FrameDecoder decoder_;
  std::string address_;
  std::string pending_;  // received bytes not yet passed to the decoder
};

}  // namespace gs::net
