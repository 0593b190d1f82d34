// A length-prefixed message session over one TCP socket, for the servers of every process
// (the simulator's agent and monitor ports, the master and swap listeners). It reads frames with
// proto::FrameDecoder, hands each payload to a callback, and queues outgoing frames.
//
// A bad peer costs only its own session: a framing error, a write queue above its cap (a peer that
// does not read), or a frame started and not finished within the stall timeout closes the session
// with a reason; the close callback is called exactly once. All callbacks run on the io_context's
// thread; operation_aborted (our own shutdown) is a normal close.
#pragma once

#include "common/net/asio.hpp"
#include <chrono>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "proto/framing.hpp"

namespace gs::net {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

/// Limits of one session.
struct SessionLimits {
  std::size_t max_frame = proto::kDefaultMaxFrame;  ///< largest payload accepted, bytes
  std::size_t max_queued = 16u << 20;                ///< bytes waiting to be written before we give up on the peer
  std::chrono::milliseconds stall_timeout{5000};     ///< a frame begun must complete within this (0: no limit)
};

/// One peer. Create with std::make_shared, set the callbacks, then call start().
class FramedSession : public std::enable_shared_from_this<FramedSession> {
 public:
  using FrameHandler = std::function<void(std::string_view payload)>;
  using CloseHandler = std::function<void(const std::string& reason)>;

  /// @param socket a connected socket, moved in.
  FramedSession(tcp::socket socket, SessionLimits limits);

  /// Called for every complete frame; the view is valid only during the call.
  void on_frame(FrameHandler handler) { on_frame_ = std::move(handler); }
  /// Called once when the session ends: peer closed, error, limit, or close().
  void on_close(CloseHandler handler) { on_close_ = std::move(handler); }

  /// Starts reading.
  void start();
  /// Queues one frame with `payload`. Closes the session when the queue would pass its cap.
  void send(std::string_view payload);
  /// Queues bytes that are already framed (one or more whole frames).
  void send_framed(std::string bytes);
  /// Ends the session with `reason` (after the queued writes when `flush` is true).
  void close(const std::string& reason, bool flush = false);

  /// "address:port" of the peer, for logs.
  [[nodiscard]] const std::string& peer() const { return peer_; }
  /// Whether the session is still open.
  [[nodiscard]] bool is_open() const { return open_; }
  /// Bytes queued and not yet written.
  [[nodiscard]] std::size_t queued_bytes() const { return queued_; }

 private:
  void read_more();
  void handle_bytes(std::string_view bytes);
  void write_next();
  void arm_stall_timer();
  void finish(const std::string& reason);

  tcp::socket socket_;
  SessionLimits limits_;
  proto::FrameDecoder decoder_;
  asio::steady_timer stall_timer_;
  std::string peer_;
  std::array<char, 65536> read_buf_{};
  std::deque<std::string> out_;
  std::size_t queued_ = 0;
  bool writing_ = false;
  bool open_ = true;
  bool closing_after_flush_ = false;
  bool frame_in_progress_ = false;
  std::string close_reason_;
  FrameHandler on_frame_;
  CloseHandler on_close_;
};

/// Accepts connections on `acceptor` until it is closed: each becomes a FramedSession with
/// `limits`, handed to `on_session` (which sets its callbacks and calls start()). Other accept
/// errors go to `on_error` and end the loop; operation_aborted (the acceptor closed) ends it quietly.
void accept_sessions(tcp::acceptor& acceptor, SessionLimits limits,
                     std::function<void(std::shared_ptr<FramedSession>)> on_session,
                     std::function<void(const boost::system::error_code&)> on_error);

/// Parses "host:port" (port required) into its parts. Throws std::invalid_argument naming `what`.
std::pair<std::string, unsigned short> split_host_port(std::string_view text, std::string_view what);

/// A listening socket bound to `host:port` (port 0: any free one; read it back with local_port).
/// Throws std::runtime_error naming the address when it cannot resolve or bind it.
tcp::acceptor listen_on(asio::io_context& io, const std::string& host, unsigned short port);

}  // namespace gs::net
