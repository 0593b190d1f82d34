#include "common/net/blocking_client.hpp"

#include <array>

namespace gs::net {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

BlockingClient::BlockingClient(const std::string& host, unsigned short port, Duration timeout, std::size_t max_frame)
    : socket_(io_), decoder_(max_frame), address_(host + ":" + std::to_string(port)) {
  boost::system::error_code ec;
  tcp::resolver resolver(io_);
  const auto endpoints = resolver.resolve(host, std::to_string(port), ec);
  if (ec) throw NetError(NetError::Kind::connect, "cannot resolve " + address_ + ": " + ec.message());

  // connect with a deadline
  bool done = false;
  boost::system::error_code result = asio::error::timed_out;
  asio::async_connect(socket_, endpoints, [&](const boost::system::error_code& e, const tcp::endpoint&) {
    result = e;
    done = true;
  });
  if (!run_until(done, timeout))
    throw NetError(NetError::Kind::connect, "cannot connect to " + address_ + ": no answer within " +
                                                std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()) +
                                                " ms");
  if (result) throw NetError(NetError::Kind::connect, "cannot connect to " + address_ + ": " + result.message());
  socket_.set_option(tcp::no_delay(true), ec);
}

bool BlockingClient::run_until(const bool& done, Duration timeout) {
  io_.restart();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done && std::chrono::steady_clock::now() < deadline) io_.run_one_until(deadline);
  if (done) return true;
  // cancel the operation and let its handler run, so nothing refers to stack state afterwards
  boost::system::error_code ignored;
  socket_.cancel(ignored);
  io_.restart();
  while (!done) io_.run_one();
  return false;
}

void BlockingClient::send(std::string_view payload, Duration timeout) {
  if (!socket_.is_open()) throw NetError(NetError::Kind::closed, "connection to " + address_ + " is closed");
  const std::string frame = proto::encode_frame(payload);
  bool done = false;
  boost::system::error_code result;
  asio::async_write(socket_, asio::buffer(frame), [&](const boost::system::error_code& e, std::size_t) {
    result = e;
    done = true;
  });
  if (!run_until(done, timeout))
    throw NetError(NetError::Kind::timeout, "sending to " + address_ + " timed out (the peer does not read)");
  if (result) throw NetError(NetError::Kind::io, "sending to " + address_ + " failed: " + result.message());
}

std::optional<std::string> BlockingClient::take_buffered() {
  std::string_view rest(pending_);
  std::optional<std::string> frame;
  while (!rest.empty() && !frame) {
    auto r = decoder_.feed(rest);
    rest.remove_prefix(r.consumed);
    if (r.status == proto::FrameStatus::bad)
      throw NetError(NetError::Kind::framing, "bad frame from " + address_ + ": " + r.reason);
    if (r.status == proto::FrameStatus::complete) frame = std::string(r.payload);
  }
  pending_.erase(0, pending_.size() - rest.size());
  return frame;
}

std::optional<std::string> BlockingClient::try_receive(Duration timeout) {
  if (!socket_.is_open()) throw NetError(NetError::Kind::closed, "connection to " + address_ + " is closed");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::array<char, 65536> buf{};
  for (;;) {
    if (auto f = take_buffered()) return f;

    // bytes that are already here are read without waiting (so a zero timeout still polls)
    boost::system::error_code ec;
    if (socket_.available(ec) > 0 && !ec) {
      const std::size_t got = socket_.read_some(asio::buffer(buf), ec);
      if (ec) throw NetError(NetError::Kind::io, "reading from " + address_ + " failed: " + ec.message());
      pending_.append(buf.data(), got);
      continue;
    }

    // otherwise wait for more, up to the deadline
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return std::nullopt;
    bool done = false;
    boost::system::error_code result;
    std::size_t got = 0;
    socket_.async_read_some(asio::buffer(buf), [&](const boost::system::error_code& e, std::size_t n) {
      result = e;
      got = n;
      done = true;
    });
    const bool in_time = run_until(done, deadline - now);
    // NOTE: a read cancelled at the deadline may still have completed with bytes: keep them
    if (!in_time && (result == asio::error::operation_aborted || got == 0)) return take_buffered();
    if (result == asio::error::eof) throw NetError(NetError::Kind::closed, address_ + " closed the connection");
    if (result && got == 0) throw NetError(NetError::Kind::io, "reading from " + address_ + " failed: " + result.message());
    pending_.append(buf.data(), got);
    if (!in_time) return take_buffered();
  }
}

std::string BlockingClient::receive(Duration timeout) {
  if (auto f = try_receive(timeout)) return std::move(*f);
  throw NetError(NetError::Kind::timeout,
                 address_ + " sent nothing within " +
                     std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()) + " ms");
}

void BlockingClient::close() {
  boost::system::error_code ignored;
  socket_.shutdown(tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
}

}  // namespace gs::net
