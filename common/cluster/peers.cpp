#include "common/cluster/peers.hpp"

#include "common/cluster/messaging.hpp"

namespace gs::cluster {

PeerTable::PeerTable(net::asio::io_context& io, std::string token, std::shared_ptr<spdlog::logger> log,
                     std::string log_prefix)
    : io_(io), token_(std::move(token)), log_(std::move(log)), prefix_(std::move(log_prefix)) {}

void PeerTable::accept(net::tcp::acceptor& acceptor, std::size_t dimension, MessageHandler message_handler,
                       CloseHandler close_handler) {
  dimension_ = dimension;
  on_message_ = std::move(message_handler);
  on_close_ = std::move(close_handler);
  net::accept_sessions(
      acceptor, net::SessionLimits{},
      [this](std::shared_ptr<net::FramedSession> s) {
        index_[s.get()] = -1;
        owners_[s.get()] = s;
        std::weak_ptr<net::FramedSession> weak = s;
        s->on_frame([this, weak](std::string_view payload) {
          if (auto locked = weak.lock()) on_frame(locked, payload);
        });
        net::FramedSession* raw = s.get();
        s->on_close([this, raw](const std::string& reason) { on_close(raw, reason); });
        s->start();
      },
      [this](const boost::system::error_code& ec) { log_->warn("{}accept: {}", prefix_, ec.message()); });
}

void PeerTable::send(net::FramedSession& peer, proto::ClusterBody body) const {
  peer.send(envelope(token_, std::move(body)));
}

void PeerTable::refuse(const std::shared_ptr<net::FramedSession>& peer, const std::string& reason) const {
  log_->warn("{}refused {}: {}", prefix_, peer->peer(), reason);
  peer->close("refused: " + reason);
}

void PeerTable::on_frame(const std::shared_ptr<net::FramedSession>& peer, std::string_view payload) {
  const auto it = index_.find(peer.get());
  if (it == index_.end()) return;
  // the message, its token
  auto parsed = proto::parse_cluster_message(payload, dimension_);
  if (!parsed) return refuse(peer, "malformed message: " + parsed.error().message());
  if (parsed.value().token != token_) return refuse(peer, "wrong token");
  on_message_(peer, it->second, parsed.value());
}

void PeerTable::on_close(net::FramedSession* peer, const std::string& reason) {
  const auto it = index_.find(peer);
  if (it == index_.end()) return;
  const int index = it->second;
  index_.erase(it);
  on_close_(peer, index, reason);
  // the session object may still be running this handler: release it later
  auto owner = owners_.extract(peer);
  if (!owner.empty()) net::asio::post(io_, [keep = std::move(owner.mapped())] {});
}

}  // namespace gs::cluster
