// The view's connection to a simulator's monitor port (rcssserver3d's, or gaitswarm-sim's): it
// connects, hands every frame it reads to a callback, and when the connection drops or cannot be
// made it tries again after a pause that doubles up to a limit. A frame above the size cap, a bad
// length prefix or a frame begun and not finished within the stall timeout drops the connection
// (and a new one starts). Silence between frames is normal: a sync-mode server without agents
// does not step. TCP keep-alive notices a peer that vanished.
//
// NOTE: after each read the link waits read_pause before it reads again, and then takes all that
// came meanwhile in one read: a few hundred reads a second instead of one per simulator cycle,
// and the frames of one read arrive together, so that the caller may skip the stale ones.
//
// All callbacks run on the io_context's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/net/asio.hpp"
#include "proto/framing.hpp"

namespace gs::view {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

/// Where to connect and how patiently.
struct MonitorLinkOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 3200;
  std::chrono::milliseconds connect_timeout{3000};  ///< one attempt, resolve and connect
  std::chrono::milliseconds retry_first{200};       ///< the first pause after a failure
  std::chrono::milliseconds retry_max{5000};        ///< the pause doubles up to this
  std::chrono::milliseconds stall_timeout{5000};    ///< a frame begun must be complete within this
  std::size_t max_frame = proto::kDefaultMaxFrame;  ///< largest frame accepted, bytes
  std::chrono::milliseconds read_pause{5};          ///< between two reads (0: read at once)

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// The state of the link, as the status callback reports it.
enum class LinkState { connecting, connected, lost };

/// One monitor connection that keeps itself up. Create with std::make_shared, set the
/// callbacks, then start().
class MonitorLink : public std::enable_shared_from_this<MonitorLink> {
 public:
  /// Called with the frames of one read, in order; the views are valid only during the call.
  using FramesHandler = std::function<void(const std::vector<std::string_view>& frames)>;
  /// Called when the state changes, with a sentence saying why (e.g. the error).
  using StateHandler = std::function<void(LinkState state, const std::string& detail)>;

  MonitorLink(asio::io_context& io, MonitorLinkOptions options);

  void on_frames(FramesHandler handler) { on_frames_ = std::move(handler); }
  void on_state(StateHandler handler) { on_state_ = std::move(handler); }

  /// Starts connecting.
  void start();
  /// Closes the connection and stops trying; no callback runs afterwards.
  void stop();
  /// Sends one message (framed) on the current connection; dropped when not connected.
  void send(std::string_view payload);
  /// Drops the current connection (the link reconnects): for a stream the caller cannot use.
  void drop(const std::string& reason);

  [[nodiscard]] LinkState state() const { return state_; }
  /// Connections made so far.
  [[nodiscard]] std::uint64_t connections() const { return connections_; }
  /// Frames received on all connections.
  [[nodiscard]] std::uint64_t frames() const { return frames_; }

 private:
  void connect();
  void read_more();
  void fail(const std::string& reason);
  void retry_later();
  void set_state(LinkState s, const std::string& detail);
  void write_next();

  asio::io_context& io_;
  MonitorLinkOptions options_;
  tcp::resolver resolver_;
  tcp::socket socket_;
  asio::steady_timer timer_;        // connect deadline, then retry pause
  asio::steady_timer stall_timer_;  // a frame in progress
  asio::steady_timer pause_timer_;  // between reads
  proto::FrameDecoder decoder_;
  std::vector<char> buf_;
  std::vector<std::string> frames_buf_;  // frames of one read, owned while the callback runs
  std::vector<std::string> out_;
  bool writing_ = false;
  std::uint64_t generation_ = 0;  // bumps at every new connection; stale handlers see it and quit
  std::chrono::milliseconds pause_;
  LinkState state_ = LinkState::connecting;
  bool stopped_ = false;
  std::uint64_t connections_ = 0;
  std::uint64_t frames_ = 0;
  FramesHandler on_frames_;
  StateHandler on_state_;
};

}  // namespace gs::view
