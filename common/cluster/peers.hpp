// The peers of a cluster server (the master's swaps, a swap's clients): every accepted session
// with the index its peer claimed in hello (-1 before), the checks every message passes before
// the server sees it (it parses, with the run's dimension, and carries the run's token), refusal
// with a logged reason, and the envelope of what is sent.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <spdlog/logger.h>
#include <string>

#include "common/net/framed_session.hpp"
#include "proto/cluster_messages.hpp"

namespace gs::cluster {

/// The sessions one server holds. All calls and callbacks run on the io_context's thread.
class PeerTable {
 public:
  /// A message that passed the checks, with the peer's index (-1 until the handler sets it).
  using MessageHandler =
      std::function<void(const std::shared_ptr<net::FramedSession>& peer, int& index, const proto::ClusterMessage&)>;
  /// A session ended; `index` is what the peer claimed (-1 if it never did).
  using CloseHandler = std::function<void(net::FramedSession* peer, int index, const std::string& reason)>;

  /// @param log_prefix put before every line logged, e.g. "swarm 0: ".
  PeerTable(net::asio::io_context& io, std::string token, std::shared_ptr<spdlog::logger> log,
            std::string log_prefix = "");

  /// Accepts peers on `acceptor` until it closes; messages must have `dimension` coordinates.
  void accept(net::tcp::acceptor& acceptor, std::size_t dimension, MessageHandler message_handler,
              CloseHandler close_handler);

  /// From now on messages must have `dimension` coordinates (0: any), e.g. once the run's
  /// params have come.
  void set_dimension(std::size_t dimension) { dimension_ = dimension; }

  /// Sends `body` in the run's envelope.
  void send(net::FramedSession& peer, proto::ClusterBody body) const;

  /// Logs why `peer` is refused and closes it; nothing else changes.
  void refuse(const std::shared_ptr<net::FramedSession>& peer, const std::string& reason) const;

 private:
  void on_frame(const std::shared_ptr<net::FramedSession>& peer, std::string_view payload);
  void on_close(net::FramedSession* peer, const std::string& reason);

  net::asio::io_context& io_;
  std::string token_;
  std::shared_ptr<spdlog::logger> log_;
  std::string prefix_;
  std::size_t dimension_ = 0;
  MessageHandler on_message_;
  CloseHandler on_close_;
  std::map<net::FramedSession*, int> index_;  // -1 until the peer said hello
  std::map<net::FramedSession*, std::shared_ptr<net::FramedSession>> owners_;
};

}  // namespace gs::cluster
