#include "view/monitor_link.hpp"

#include <algorithm>
#include <stdexcept>

namespace gs::view {

void MonitorLinkOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (host.empty()) bad("monitor host is empty");
  if (port == 0) bad("monitor port 0: give the simulator's monitor port");
  if (connect_timeout.count() < 10) bad("monitor connect timeout " + std::to_string(connect_timeout.count()) + " ms is under 10 ms");
  if (retry_first.count() < 1 || retry_max < retry_first)
    bad("monitor retry pauses " + std::to_string(retry_first.count()) + ".." + std::to_string(retry_max.count()) +
        " ms: need 1 <= first <= max");
  if (max_frame < 1024) bad("monitor max frame " + std::to_string(max_frame) + " bytes is under 1024");
  if (read_pause.count() < 0 || read_pause.count() > 1000)
    bad("monitor read pause " + std::to_string(read_pause.count()) + " ms must be in 0..1000");
}

MonitorLink::MonitorLink(asio::io_context& io, MonitorLinkOptions options)
    : io_(io),
      options_(std::move(options)),
      resolver_(io),
      socket_(io),
      timer_(io),
      stall_timer_(io),
      pause_timer_(io),
      decoder_(options_.max_frame),
      buf_(1u << 20),
      pause_(options_.retry_first) {
  options_.validate();
}

void MonitorLink::start() {
  stopped_ = false;
  connect();
}

void MonitorLink::stop() {
  stopped_ = true;
  ++generation_;
  boost::system::error_code ignored;
  resolver_.cancel();
  socket_.close(ignored);
  timer_.cancel();
  stall_timer_.cancel();
  pause_timer_.cancel();
}

void MonitorLink::set_state(LinkState s, const std::string& detail) {
  state_ = s;
  if (on_state_ && !stopped_) on_state_(s, detail);
}

void MonitorLink::connect() {
  const std::uint64_t gen = ++generation_;
  decoder_.reset();
  out_.clear();
  writing_ = false;
  set_state(LinkState::connecting, "connecting to " + options_.host + ":" + std::to_string(options_.port));
  auto self = shared_from_this();
  // one deadline for resolving and connecting
  timer_.expires_after(options_.connect_timeout);
  timer_.async_wait([this, self, gen](const boost::system::error_code& ec) {
    if (ec || gen != generation_ || state_ != LinkState::connecting) return;
    fail("no connection within " + std::to_string(options_.connect_timeout.count()) + " ms");
  });
  resolver_.async_resolve(
      options_.host, std::to_string(options_.port),
      [this, self, gen](const boost::system::error_code& ec, const tcp::resolver::results_type& results) {
        if (gen != generation_) return;
        if (ec) return fail("cannot resolve " + options_.host + ": " + ec.message());
        asio::async_connect(socket_, results, [this, self, gen](const boost::system::error_code& ec2, const tcp::endpoint&) {
          if (gen != generation_) return;
          if (ec2) return fail("cannot connect: " + ec2.message());
          timer_.cancel();
          boost::system::error_code ignored;
          socket_.set_option(tcp::no_delay(true), ignored);
          socket_.set_option(asio::socket_base::keep_alive(true), ignored);
          ++connections_;
          pause_ = options_.retry_first;
          set_state(LinkState::connected, "connected to " + options_.host + ":" + std::to_string(options_.port));
          read_more();
        });
      });
}

void MonitorLink::read_more() {
  const std::uint64_t gen = generation_;
  auto self = shared_from_this();
  socket_.async_read_some(asio::buffer(buf_), [this, self, gen](const boost::system::error_code& ec, std::size_t n) {
    if (gen != generation_) return;
    if (ec) return fail(ec == asio::error::eof ? "the server closed the connection" : "read failed: " + ec.message());
    // cut the bytes into whole frames; a frame split across reads waits in the decoder
    std::string_view chunk(buf_.data(), n);
    std::size_t count = 0;
    bool partial = false;
    while (!chunk.empty()) {
      const proto::FrameResult r = decoder_.feed(chunk);
      chunk.remove_prefix(r.consumed);
      if (r.status == proto::FrameStatus::bad) return fail("bad frame: " + r.reason);
      if (r.status == proto::FrameStatus::complete) {
        if (frames_buf_.size() <= count) frames_buf_.emplace_back();
        frames_buf_[count++].assign(r.payload);
        partial = false;
      } else {
        partial = r.consumed > 0 || partial;
      }
    }
    frames_ += count;
    if (count > 0 && on_frames_) {
      std::vector<std::string_view> views(frames_buf_.begin(), frames_buf_.begin() + static_cast<std::ptrdiff_t>(count));
      on_frames_(views);
      if (gen != generation_) return;  // the handler dropped or stopped the link
    }
    // a frame begun must finish within the stall timeout
    if (partial && options_.stall_timeout.count() > 0) {
      stall_timer_.expires_after(options_.stall_timeout);
      stall_timer_.async_wait([this, self, gen](const boost::system::error_code& tec) {
        if (tec || gen != generation_) return;
        fail("a frame stayed incomplete for " + std::to_string(options_.stall_timeout.count()) + " ms");
      });
    } else if (count > 0) {
      stall_timer_.cancel();
    }
    // a full buffer: more is waiting now; else give the next frames time to gather
    if (n == buf_.size() || options_.read_pause.count() == 0) return read_more();
    pause_timer_.expires_after(options_.read_pause);
    pause_timer_.async_wait([this, self, gen](const boost::system::error_code& pec) {
      if (!pec && gen == generation_) read_more();
    });
  });
}

void MonitorLink::send(std::string_view payload) {
  if (state_ != LinkState::connected) return;
  out_.push_back(proto::encode_frame(payload));
  if (!writing_) write_next();
}

void MonitorLink::write_next() {
  if (out_.empty()) {
    writing_ = false;
    return;
  }
  writing_ = true;
  const std::uint64_t gen = generation_;
  auto self = shared_from_this();
  asio::async_write(socket_, asio::buffer(out_.front()), [this, self, gen](const boost::system::error_code& ec, std::size_t) {
    if (gen != generation_) return;
    if (ec) return fail("write failed: " + ec.message());
    out_.erase(out_.begin());
    write_next();
  });
}

void MonitorLink::drop(const std::string& reason) {
  if (stopped_) return;
  fail(reason);
}

void MonitorLink::fail(const std::string& reason) {
  if (stopped_) return;
  ++generation_;
  boost::system::error_code ignored;
  resolver_.cancel();
  socket_.close(ignored);
  stall_timer_.cancel();
  pause_timer_.cancel();
  set_state(LinkState::lost, reason);
  retry_later();
}

void MonitorLink::retry_later() {
  const std::uint64_t gen = generation_;
  auto self = shared_from_this();
  timer_.expires_after(pause_);
  pause_ = std::min(options_.retry_max, pause_ * 2);
  timer_.async_wait([this, self, gen](const boost::system::error_code& ec) {
    if (ec || gen != generation_ || stopped_) return;
    socket_ = tcp::socket(io_);
    connect();
  });
}

}  // namespace gs::view
