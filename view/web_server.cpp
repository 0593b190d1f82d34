#include "view/web_server.hpp"

#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/net/framed_session.hpp"

namespace gs::view {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

void WebOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (bind.empty()) bad("http bind address is empty");
  if (max_clients < 1 || max_clients > 10000) bad("max clients " + std::to_string(max_clients) + " must be in 1..10000");
  if (max_queued_bytes < 4096) bad("max queued bytes " + std::to_string(max_queued_bytes) + " is under 4096");
  if (request_timeout.count() < 10) bad("request timeout under 10 ms");
  if (ws_idle_timeout.count() < 100) bad("websocket idle timeout under 100 ms");
}

// ---- one WebSocket client -------------------------------------------------------------------

class WebServer::Client : public std::enable_shared_from_this<WebServer::Client> {
 public:
  Client(WebServer& server, tcp::socket socket) : server_(server), ws_(std::move(socket)) {
    boost::system::error_code ec;
    const auto ep = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    peer_ = ec ? "?" : ep.address().to_string() + ":" + std::to_string(ep.port());
  }

  // takes over the upgrade request and answers it
  void run(http::request<http::string_body> request) {
    websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
    t.handshake_timeout = server_.options_.request_timeout;
    t.idle_timeout = server_.options_.ws_idle_timeout;
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(4096);
    beast::get_lowest_layer(ws_).expires_never();
    auto self = shared_from_this();
    ws_.async_accept(request, [this, self](const beast::error_code& ec) {
      if (ec) return close("handshake failed: " + ec.message());
      server_.clients_.insert(self);
      ++server_.stats_.clients_total;
      server_.stats_.clients_now = server_.clients_.size();
      server_.event("browser " + peer_ + " connected (" + std::to_string(server_.clients_.size()) + " now)");
      if (server_.welcome_)
        for (auto& f : server_.welcome_()) push(f);
      read();
    });
  }

  // the newest scene frame: replaces one that was not written yet
  void push_scene(const Frame& frame) {
    if (paused_ || closed_) return;
    if (scene_) ++server_.stats_.scene_frames_dropped;
    scene_ = frame;
    write_next();
  }

  // a frame every client must get, within the byte cap
  void push(const Frame& frame) {
    if (closed_) return;
    queued_bytes_ += frame->size();
    if (queued_bytes_ > server_.options_.max_queued_bytes) {
      ++server_.stats_.clients_dropped;
      return close("too slow: " + std::to_string(queued_bytes_) + " bytes waiting");
    }
    queue_.push_back(frame);
    write_next();
  }

  void close(const std::string& reason) {
    if (closed_) return;
    closed_ = true;
    auto self = shared_from_this();
    if (server_.clients_.erase(self) > 0)
      server_.event("browser " + peer_ + " left: " + reason + " (" + std::to_string(server_.clients_.size()) + " now)");
    server_.stats_.clients_now = server_.clients_.size();
    beast::get_lowest_layer(ws_).close();
  }

 private:
  void read() {
    auto self = shared_from_this();
    ws_.async_read(in_, [this, self](const beast::error_code& ec, std::size_t) {
      if (ec) return close(ec == websocket::error::closed ? "closed by the browser" : ec.message());
      // {"pause": true|false}; other objects go to the message handler, anything else is ignored
      const std::string text = beast::buffers_to_string(in_.data());
      const auto msg = nlohmann::json::parse(text, nullptr, false);
      in_.consume(in_.size());
      if (msg.is_object() && msg.contains("pause") && msg["pause"].is_boolean()) {
        paused_ = msg["pause"].get<bool>();
        if (paused_) scene_.reset();
      } else if (msg.is_object() && server_.on_message_) {
        server_.on_message_(text);
      }
      read();
    });
  }

  void write_next() {
    if (writing_ || closed_) return;
    if (!queue_.empty()) {
      current_ = queue_.front();
      queue_.pop_front();
      queued_bytes_ -= current_->size();
    } else if (scene_) {
      current_ = std::move(scene_);
      scene_.reset();
      ++server_.stats_.scene_frames_sent;
    } else {
      return;
    }
    writing_ = true;
    ws_.text(true);
    auto self = shared_from_this();
    ws_.async_write(asio::buffer(*current_), [this, self](const beast::error_code& ec, std::size_t) {
      writing_ = false;
      current_.reset();
      if (ec) return close("write failed: " + ec.message());
      write_next();
    });
  }

  WebServer& server_;
  websocket::stream<beast::tcp_stream> ws_;
  std::string peer_;
  beast::flat_buffer in_;
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  Frame scene_;
  Frame current_;
  bool writing_ = false;
  bool paused_ = false;
  bool closed_ = false;
};

// ---- one HTTP connection ----------------------------------------------------------------------

class WebServer::HttpSession : public std::enable_shared_from_this<WebServer::HttpSession> {
 public:
  HttpSession(WebServer& server, tcp::socket socket) : server_(server), stream_(std::move(socket)) {}

  void run() { read(); }
  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.close();
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(8192);
    parser_->body_limit(8192);
    stream_.expires_after(server_.options_.request_timeout);
    auto self = shared_from_this();
    http::async_read(stream_, buffer_, *parser_, [this, self](const beast::error_code& ec, std::size_t) {
      if (ec == http::error::end_of_stream || ec == beast::error::timeout) return close();
      if (ec) return reply_error(http::status::bad_request, "bad request: " + ec.message());
      handle(parser_->release());
    });
  }

  void handle(http::request<http::string_body> req) {
    ++server_.stats_.requests;
    const std::string target(req.target());
    if (websocket::is_upgrade(req)) {
      if (target != "/ws") return reply_error(http::status::not_found, "no WebSocket at " + target);
      if (server_.clients_.size() >= server_.options_.max_clients)
        return reply_error(http::status::service_unavailable, "too many browsers connected");
      stream_.expires_never();
      std::make_shared<Client>(server_, stream_.release_socket())->run(std::move(req));
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return reply_error(http::status::method_not_allowed, "only GET and HEAD");
    // the path without a query
    const std::string path = target.substr(0, target.find('?'));
    if (path == "/stats") {
      const WebStats& s = server_.stats_;
      const nlohmann::json j = {{"requests", s.requests},
                                {"clients_total", s.clients_total},
                                {"clients_now", s.clients_now},
                                {"clients_dropped", s.clients_dropped},
                                {"scene_frames_sent", s.scene_frames_sent},
                                {"scene_frames_dropped", s.scene_frames_dropped}};
      return reply(req, http::status::ok, "application/json", j.dump());
    }
    const auto it = server_.assets_.find(path);
    if (it == server_.assets_.end()) return reply_error(http::status::not_found, "nothing at " + path);
    reply(req, http::status::ok, it->second.content_type, it->second.body);
  }

  void reply(const http::request<http::string_body>& req, http::status status, const std::string& type,
             const std::string& body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req.version());
    res->set(http::field::server, "gaitswarm-view");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-cache");
    res->keep_alive(req.keep_alive());
    if (req.method() != http::verb::head) res->body() = body;
    res->content_length(body.size());
    write(res);
  }

  void reply_error(http::status status, const std::string& text) {
    auto res = std::make_shared<http::response<http::string_body>>(status, 11);
    res->set(http::field::server, "gaitswarm-view");
    res->set(http::field::content_type, "text/plain; charset=utf-8");
    res->keep_alive(false);
    res->body() = text + "\n";
    res->prepare_payload();
    write(res);
  }

  void write(const std::shared_ptr<http::response<http::string_body>>& res) {
    auto self = shared_from_this();
    stream_.expires_after(server_.options_.request_timeout);
    http::async_write(stream_, *res, [this, self, res](const beast::error_code& ec, std::size_t) {
      if (ec || !res->keep_alive()) return close();
      read();
    });
  }

  WebServer& server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

// ---- the server -------------------------------------------------------------------------------

WebServer::WebServer(asio::io_context& io, WebOptions options, Assets assets)
    : io_(io), options_((options.validate(), std::move(options))), assets_(std::move(assets)),
      acceptor_(net::listen_on(io, options_.bind, options_.port)) {}

WebServer::~WebServer() { stop(); }

unsigned short WebServer::port() const { return acceptor_.local_endpoint().port(); }

void WebServer::start() {
  stopped_ = false;
  accept();
}

void WebServer::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || stopped_) return;
    if (ec) {
      event("accept failed: " + ec.message());
    } else {
      auto session = std::make_shared<HttpSession>(*this, std::move(socket));
      // forget sessions that are gone, remember this one for stop()
      for (auto it = sessions_.begin(); it != sessions_.end();) it = it->expired() ? sessions_.erase(it) : std::next(it);
      sessions_.insert(session);
      session->run();
    }
    accept();
  });
}

void WebServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  for (const auto& w : sessions_)
    if (auto s = w.lock()) s->close();
  sessions_.clear();
  const auto clients = clients_;
  for (const auto& c : clients) c->close("the view stops");
}

void WebServer::send_scene(const Frame& frame) {
  const auto clients = clients_;
  for (const auto& c : clients) c->push_scene(frame);
}

void WebServer::send_all(const Frame& frame) {
  const auto clients = clients_;
  for (const auto& c : clients) c->push(frame);
}

void WebServer::event(const std::string& text) const {
  if (on_event_) on_event_(text);
}

}  // namespace gs::view
