#include "common/net/framed_session.hpp"

#include <charconv>
#include <stdexcept>

namespace gs::net {

FramedSession::FramedSession(tcp::socket socket, SessionLimits limits)
    : socket_(std::move(socket)),
      limits_(limits),
      decoder_(limits.max_frame),
      stall_timer_(socket_.get_executor()) {
  boost::system::error_code ec;
  const auto ep = socket_.remote_endpoint(ec);
  peer_ = ec ? std::string("unknown peer") : ep.address().to_string() + ":" + std::to_string(ep.port());
  socket_.set_option(tcp::no_delay(true), ec);
}

void FramedSession::start() { read_more(); }

void FramedSession::read_more() {
  socket_.async_read_some(asio::buffer(read_buf_),
                          [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
                            if (!self->open_) return;
                            if (ec) {
                              self->finish(ec == asio::error::eof ? "peer closed the connection"
                                                                  : "read failed: " + ec.message());
                              return;
                            }
                            self->handle_bytes(std::string_view(self->read_buf_.data(), n));
                            if (self->open_) self->read_more();
                          });
}

void FramedSession::handle_bytes(std::string_view bytes) {
  // hand every complete frame to the callback; the callback may close us
  while (!bytes.empty() && open_) {
    auto r = decoder_.feed(bytes);
    bytes.remove_prefix(r.consumed);
    if (r.status == proto::FrameStatus::bad) {
      finish("framing error: " + r.reason);
      return;
    }
    if (r.status == proto::FrameStatus::complete) {
      frame_in_progress_ = false;
      if (on_frame_) on_frame_(r.payload);
    } else {
      frame_in_progress_ = true;
    }
  }
  // a frame left half-sent must finish within the stall timeout
  if (open_) {
    if (frame_in_progress_)
      arm_stall_timer();
    else
      stall_timer_.cancel();
  }
}

void FramedSession::arm_stall_timer() {
  if (limits_.stall_timeout.count() <= 0) return;
  if (stall_timer_.expiry() > std::chrono::steady_clock::now()) return;  // already armed
  stall_timer_.expires_after(limits_.stall_timeout);
  stall_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (ec || !self->open_ || !self->frame_in_progress_) return;
    self->finish("stalled in the middle of a frame for " + std::to_string(self->limits_.stall_timeout.count()) +
                 " ms");
  });
}

void FramedSession::send(std::string_view payload) {
  if (!open_) return;
  send_framed(proto::encode_frame(payload));
}

void FramedSession::send_framed(std::string bytes) {
  if (!open_ || closing_after_flush_) return;
  if (queued_ + bytes.size() > limits_.max_queued) {
    finish("peer is not reading: " + std::to_string(queued_) + " bytes queued (cap " +
           std::to_string(limits_.max_queued) + ")");
    return;
  }
  queued_ += bytes.size();
  out_.push_back(std::move(bytes));
  if (!writing_) write_next();
}

void FramedSession::write_next() {
  if (out_.empty()) {
    writing_ = false;
    if (closing_after_flush_) finish(close_reason_);
    return;
  }
  writing_ = true;
  asio::async_write(socket_, asio::buffer(out_.front()),
                    [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                      if (!self->open_) return;
                      if (ec) {
                        self->finish("write failed: " + ec.message());
                        return;
                      }
                      self->queued_ -= self->out_.front().size();
                      self->out_.pop_front();
                      self->write_next();
                    });
}

void FramedSession::close(const std::string& reason, bool flush) {
  if (!open_) return;
  if (flush && writing_) {
    closing_after_flush_ = true;
    close_reason_ = reason;
    return;
  }
  finish(reason);
}

void FramedSession::finish(const std::string& reason) {
  if (!open_) return;
  open_ = false;
  boost::system::error_code ignored;
  stall_timer_.cancel();
  socket_.shutdown(tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
  out_.clear();
  queued_ = 0;
  if (on_close_) {
    auto handler = std::move(on_close_);
    on_close_ = nullptr;
    on_frame_ = nullptr;
    handler(reason);
  }
}

void accept_sessions(tcp::acceptor& acceptor, SessionLimits limits,
                     std::function<void(std::shared_ptr<FramedSession>)> on_session,
                     std::function<void(const boost::system::error_code&)> on_error) {
  acceptor.async_accept([&acceptor, limits, on_session = std::move(on_session), on_error = std::move(on_error)](
                            const boost::system::error_code& ec, tcp::socket socket) mutable {
    if (ec) {
      if (ec != asio::error::operation_aborted && on_error) on_error(ec);
      return;
    }
    on_session(std::make_shared<FramedSession>(std::move(socket), limits));
    accept_sessions(acceptor, limits, std::move(on_session), std::move(on_error));
  });
}

std::pair<std::string, unsigned short> split_host_port(std::string_view text, std::string_view what) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument(std::string(what) + " '" + std::string(text) + "' is not HOST:PORT");
  unsigned port = 0;
  const auto digits = text.substr(colon + 1);
  auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (err != std::errc() || end != digits.data() + digits.size() || port > 65535)
    throw std::invalid_argument(std::string(what) + " '" + std::string(text) + "' has a bad port (0..65535)");
  return {std::string(text.substr(0, colon)), static_cast<unsigned short>(port)};
}

tcp::acceptor listen_on(asio::io_context& io, const std::string& host, unsigned short port) {
  tcp::resolver resolver(io);
  boost::system::error_code ec;
  const auto results = resolver.resolve(host, std::to_string(port), tcp::resolver::passive, ec);
  if (ec || results.empty()) throw std::runtime_error("cannot resolve listen address '" + host + "': " + ec.message());
  const tcp::endpoint ep = results.begin()->endpoint();
  tcp::acceptor acceptor(io);
  try {
    acceptor.open(ep.protocol());
    acceptor.set_option(tcp::acceptor::reuse_address(true));
    acceptor.bind(ep);
    acceptor.listen();
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " + e.code().message());
  }
  return acceptor;
}

}  // namespace gs::net
