#include "common/net/framed_session.hpp"

#include <catch2/catch.hpp>
#include <thread>

#include "common/net/blocking_client.hpp"
#include "proto/framing.hpp"

using namespace std::chrono_literals;
using gs::net::BlockingClient;
using gs::net::FramedSession;
using gs::net::NetError;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

// An echo server on 127.0.0.1, port 0, on its own thread; it records why sessions closed.
struct EchoServer {
  asio::io_context io;
  tcp::acceptor acceptor = gs::net::listen_on(io, "127.0.0.1", 0);
  gs::net::SessionLimits limits;
  std::vector<std::string> close_reasons;
  std::mutex mutex;
  std::thread thread;

  explicit EchoServer(gs::net::SessionLimits l = {}) : limits(l) {
    accept();
    thread = std::thread([this] { io.run(); });
  }
  ~EchoServer() {
    io.stop();
    thread.join();
  }
  unsigned short port() const { return acceptor.local_endpoint().port(); }
  void accept() {
    acceptor.async_accept([this](const boost::system::error_code& ec, tcp::socket s) {
      if (ec) return;
      auto session = std::make_shared<FramedSession>(std::move(s), limits);
      session->on_frame([session_ptr = session.get()](std::string_view p) {
        if (p == "quit")
          session_ptr->close("asked to quit", true);
        else
          session_ptr->send(std::string("echo:") + std::string(p));
      });
      session->on_close([this](const std::string& why) {
        std::lock_guard lock(mutex);
        close_reasons.push_back(why);
      });
      session->start();
      accept();
    });
  }
  std::vector<std::string> reasons() {
    std::lock_guard lock(mutex);
    return close_reasons;
  }
};

// raw bytes to a port, for inputs a well-behaved client never sends
void send_raw(tcp::socket& s, std::string_view bytes) { asio::write(s, asio::buffer(bytes.data(), bytes.size())); }

bool wait_for(const std::function<bool()>& cond, std::chrono::milliseconds limit = 3000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return cond();
}

}  // namespace

TEST_CASE("a blocking client and a framed session exchange messages on loopback", "[e2e][net]") {
  EchoServer server;
  BlockingClient client("127.0.0.1", server.port(), 2s);
  for (int i = 0; i < 100; ++i) {
    // NOTE: appended, not "m" + std::to_string(i): GCC 12 flags that with a false -Wrestrict (bug 105329)
    std::string text(1, 'm');
    text += std::to_string(i);
    client.send(text, 1s);
    CHECK(client.receive(1s) == "echo:m" + std::to_string(i));
  }
  // several frames in one burst come back in order
  client.send("a", 1s);
  client.send("b", 1s);
  CHECK(client.receive(1s) == "echo:a");
  CHECK(client.receive(1s) == "echo:b");
  client.send("quit", 1s);
  CHECK_THROWS_AS(client.receive(2s), NetError);
  CHECK(wait_for([&] { return server.reasons().size() == 1; }));
  CHECK(server.reasons().at(0) == "asked to quit");
}

TEST_CASE("a receive with nothing sent times out within its deadline", "[e2e][net]") {
  EchoServer server;
  BlockingClient client("127.0.0.1", server.port(), 2s);
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_FALSE(client.try_receive(200ms).has_value());
  const auto waited = std::chrono::steady_clock::now() - t0;
  CHECK(waited >= 200ms);
  CHECK(waited < 1500ms);
  try {
    (void)client.receive(100ms);
    FAIL("no timeout");
  } catch (const NetError& e) {
    CHECK(e.kind() == NetError::Kind::timeout);
  }
  // the connection still works after a timeout
  client.send("x", 1s);
  CHECK(client.receive(1s) == "echo:x");

  // a zero timeout still polls what has arrived
  client.send("y", 1s);
  client.send("z", 1s);
  std::this_thread::sleep_for(100ms);
  CHECK(client.try_receive(0ms) == std::optional<std::string>("echo:y"));
  CHECK(client.try_receive(0ms) == std::optional<std::string>("echo:z"));
  CHECK_FALSE(client.try_receive(0ms).has_value());
}

TEST_CASE("polling with short deadlines loses no frame that arrives at a deadline", "[e2e][net]") {
  // a read cancelled at its deadline can complete with bytes at the same moment: they must be
  // kept (gaitswarm-sim-load polls its agents so, and a lost perception stalls a sync-mode world)
  asio::io_context io;
  tcp::acceptor acceptor = gs::net::listen_on(io, "127.0.0.1", 0);
  constexpr int n = 4000;
  std::thread pusher([&] {
    tcp::socket s = acceptor.accept();
    for (int i = 0; i < n; ++i) {
      send_raw(s, gs::proto::encode_frame(std::to_string(i)));
      if (i % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(40));
    }
  });
  BlockingClient client("127.0.0.1", acceptor.local_endpoint().port(), 2s);
  int next = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (next < n && std::chrono::steady_clock::now() < deadline) {
    if (auto f = client.try_receive(next % 2 == 0 ? 0us : 30us)) {
      REQUIRE(*f == std::to_string(next));
      ++next;
    }
  }
  pusher.join();
  CHECK(next == n);
}

TEST_CASE("connecting to a closed port fails with a clear error", "[e2e][net]") {
  unsigned short port = 0;
  {
    asio::io_context io;
    auto a = gs::net::listen_on(io, "127.0.0.1", 0);
    port = a.local_endpoint().port();
  }
  try {
    BlockingClient c("127.0.0.1", port, 1s);
    FAIL("connected to a closed port");
  } catch (const NetError& e) {
    CHECK(e.kind() == NetError::Kind::connect);
    CHECK_THAT(e.what(), Catch::Contains("127.0.0.1:" + std::to_string(port)));
  }
}

TEST_CASE("an oversized length prefix closes only that session", "[e2e][net]") {
  gs::net::SessionLimits limits;
  limits.max_frame = 1024;
  EchoServer server(limits);
  BlockingClient good("127.0.0.1", server.port(), 2s);

  asio::io_context io;
  tcp::socket bad(io);
  bad.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  send_raw(bad, std::string("\x7f\xff\xff\xff", 4));
  CHECK(wait_for([&] { return server.reasons().size() == 1; }));
  CHECK_THAT(server.reasons().at(0), Catch::Contains("framing error"));

  good.send("still here", 1s);
  CHECK(good.receive(1s) == "echo:still here");
}

TEST_CASE("a peer that stalls in the middle of a frame is closed after the stall timeout", "[e2e][net]") {
  gs::net::SessionLimits limits;
  limits.stall_timeout = 200ms;
  EchoServer server(limits);
  asio::io_context io;
  tcp::socket stalled(io);
  stalled.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  send_raw(stalled, std::string("\0\0\0\x10half", 8));
  CHECK(wait_for([&] { return server.reasons().size() == 1; }));
  CHECK_THAT(server.reasons().at(0), Catch::Contains("stalled"));
}

TEST_CASE("host:port parsing names what is wrong", "[unit][net]") {
  CHECK(gs::net::split_host_port("127.0.0.1:3100", "--sim") == std::pair<std::string, unsigned short>{"127.0.0.1", 3100});
  CHECK_THROWS_WITH(gs::net::split_host_port("localhost", "--sim"), Catch::Contains("--sim 'localhost'"));
  CHECK_THROWS_WITH(gs::net::split_host_port("h:99999", "--swap"), Catch::Contains("bad port"));
  CHECK_THROWS_WITH(gs::net::split_host_port("h:12x", "--swap"), Catch::Contains("bad port"));
}
