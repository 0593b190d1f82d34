// The view's web side (Boost.Beast): an HTTP server for the page and its scripts, and WebSocket
// clients on /ws that get the view's frames (view/frames.hpp).
//
// A slow or closed browser costs only itself: each client has one slot for the newest scene
// frame (a frame not yet written is replaced by the next one and counted as dropped) and a queue
// for the other frames, capped in bytes (past the cap the client is closed as too slow). A
// client that sends {"pause":true} gets no scene frames until {"pause":false}. Requests are read
// with a deadline and a size cap; WebSocket clients are pinged and closed when they stop
// answering. All handlers run on the io_context's thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/net/asio.hpp"

namespace gs::view {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

/// A file the server answers with, held in memory.
struct Asset {
  std::string content_type;  ///< e.g. "text/html; charset=utf-8"
  std::string body;
};

/// Request path ("/", "/view.js", ...) -> asset.
using Assets = std::map<std::string, Asset, std::less<>>;

/// Where to listen and the limits.
struct WebOptions {
  std::string bind = "127.0.0.1";
  unsigned short port = 8080;                    ///< 0: any free port (read it back with port())
  std::size_t max_clients = 32;                  ///< WebSocket clients at once; more get 503
  std::size_t max_queued_bytes = 8u << 20;       ///< per client, frames other than scene frames
  std::chrono::milliseconds request_timeout{10000};  ///< to read one HTTP request
  std::chrono::milliseconds ws_idle_timeout{20000};  ///< a client that answers no ping for this long is closed

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// Counters of the web side.
struct WebStats {
  std::uint64_t requests = 0;        ///< HTTP requests answered
  std::uint64_t clients_total = 0;   ///< WebSocket clients accepted
  std::uint64_t clients_now = 0;
  std::uint64_t clients_dropped = 0; ///< closed as too slow
  std::uint64_t scene_frames_sent = 0;
  std::uint64_t scene_frames_dropped = 0;  ///< replaced before they were written
};

/// A frame shared by every client it goes to.
using Frame = std::shared_ptr<const std::string>;

class WebServer {
 public:
  /// Frames a new WebSocket client gets first, in order.
  using Welcome = std::function<std::vector<Frame>()>;
  /// Notable events (a client came, left or was dropped), as sentences for the caller's log.
  using EventHandler = std::function<void(const std::string& event)>;

  /// Binds `options.bind:options.port` (throws std::runtime_error naming the address when it
  /// cannot) and serves `assets`.
  WebServer(asio::io_context& io, WebOptions options, Assets assets);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  void on_welcome(Welcome welcome) { welcome_ = std::move(welcome); }
  void on_event(EventHandler handler) { on_event_ = std::move(handler); }
  /// Called with every JSON object a browser sends other than {"pause":..} (e.g. the log
  /// player's controls), as text.
  using MessageHandler = std::function<void(const std::string& message)>;
  void on_message(MessageHandler handler) { on_message_ = std::move(handler); }

  /// Starts accepting.
  void start();
  /// Closes the listener and every client.
  void stop();

  /// The port it listens on.
  [[nodiscard]] unsigned short port() const;

  /// Offers the newest scene frame to every client that is not paused.
  void send_scene(const Frame& frame);
  /// Queues a frame that every client must get (status, run progress).
  void send_all(const Frame& frame);

  [[nodiscard]] const WebStats& stats() const { return stats_; }

  class Client;  // one WebSocket client (web_server.cpp)
  class HttpSession;

 private:
  friend class Client;
  friend class HttpSession;
  void accept();
  void event(const std::string& text) const;

  asio::io_context& io_;
  WebOptions options_;
  Assets assets_;
  tcp::acceptor acceptor_;
  std::set<std::shared_ptr<Client>> clients_;
  std::set<std::weak_ptr<HttpSession>, std::owner_less<std::weak_ptr<HttpSession>>> sessions_;
  WebStats stats_;
  Welcome welcome_;
  EventHandler on_event_;
  MessageHandler on_message_;
  bool stopped_ = false;
};

}  // namespace gs::view
