// The view's web server in-process on 127.0.0.1 (port 0): the page and Three.js over HTTP, frames
// over the WebSocket, a browser that reads nothing costing only itself, and pause.
#include "view/web_server.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "tests/view/ws_client.hpp"
#include "view/assets.hpp"

using namespace gs;
using nlohmann::json;

namespace {

// a WebServer on its own io thread
class ServerThread {
 public:
  explicit ServerThread(view::WebOptions options) {
    options.bind = "127.0.0.1";
    options.port = 0;
    server_ = std::make_unique<view::WebServer>(io_, options, view::load_assets(view::default_three_dir()));
    server_->on_welcome([] { return std::vector<view::Frame>{frame(json{{"type", "hello"}}.dump())}; });
    server_->start();
    thread_ = std::thread([this] { io_.run(); });
  }
  static view::Frame frame(std::string text) { return std::make_shared<const std::string>(std::move(text)); }

  // runs `fn` on the server's thread and waits for it
  template <class F>
  auto run(F fn) {
    std::packaged_task<decltype(fn())()> task(fn);
    auto result = task.get_future();
    boost::asio::post(io_, [&task] { task(); });
    return result.get();
  }
  ~ServerThread() {
    run([this] { server_->stop(); });
    io_.stop();
    thread_.join();
  }
  [[nodiscard]] unsigned short port() const { return server_->port(); }
  view::WebServer& server() { return *server_; }

 private:
  boost::asio::io_context io_;
  std::unique_ptr<view::WebServer> server_;
  std::thread thread_;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string scene(int seq, std::size_t padding = 0) {
  return json{{"type", "scene"}, {"seq", seq}, {"pad", std::string(padding, 'x')}}.dump();
}

}  // namespace

TEST_CASE("the page and Debian's Three.js over HTTP", "[e2e]") {
  ServerThread s({});
  const auto [status, page] = test::http_request(s.port(), "/");
  CHECK(status == 200);
  CHECK(page.find("<script src=\"/three/three.min.js\"></script>") != std::string::npos);
  CHECK(page.find("/view.js") != std::string::npos);
  // the file as libjs-three installed it, byte for byte
  const auto three = test::http_request(s.port(), "/three/three.min.js");
  CHECK(three.first == 200);
  const std::string on_disk = read_file(view::default_three_dir() / "build" / "three.min.js");
  REQUIRE(!on_disk.empty());
  CHECK(three.second == on_disk);
  CHECK(test::http_request(s.port(), "/three/OrbitControls.js").second.find("OrbitControls") != std::string::npos);
  CHECK(test::http_request(s.port(), "/view.js?v=1").first == 200);
  // what is not there, and what is not allowed
  const auto missing = test::http_request(s.port(), "/etc/passwd");
  CHECK(missing.first == 404);
  CHECK(missing.second.find("nothing at /etc/passwd") != std::string::npos);
  CHECK(test::http_request(s.port(), "/", test::http::verb::post).first == 405);
  const json stats = json::parse(test::http_request(s.port(), "/stats").second);
  CHECK(stats["requests"].get<int>() >= 6);
}

TEST_CASE("a browser that reads nothing loses its own frames and is dropped, while the others get theirs", "[e2e]") {
  view::WebOptions o;
  o.max_queued_bytes = 64 * 1024;
  ServerThread s(o);
  // the slow one: a tiny receive buffer and no reads after the handshake
  test::WsClient slow(s.port(), "/ws", 4096);
  test::WsClient fast(s.port());
  CHECK(fast.read_type("hello")["type"] == "hello");
  REQUIRE(s.run([&] { return s.server().stats().clients_now; }) == 2);

  // 200 scene frames of 32 KiB: the fast client reads along and sees the last one
  std::thread reader;
  int last_seq = -1, scene_frames = 0;
  reader = std::thread([&] {
    for (;;) {
      const auto f = fast.read_type("scene");
      ++scene_frames;
      last_seq = f["seq"].get<int>();
      if (last_seq == 200) return;
    }
  });
  for (int i = 1; i <= 200; ++i) {
    auto f = ServerThread::frame(scene(i, 32 * 1024));
    s.run([&] { s.server().send_scene(f); });
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  reader.join();
  CHECK(last_seq == 200);
  const view::WebStats mid = s.run([&] { return s.server().stats(); });
  // the slow client's frames were replaced while its socket was full
  CHECK(mid.scene_frames_dropped > 0);
  CHECK(mid.clients_dropped == 0);

  // frames every client must get: the slow one passes its byte cap and is closed, the fast one gets all
  int marks = 0;
  reader = std::thread([&] {
    for (int i = 0; i < 12; ++i) marks += fast.read_type("mark")["n"] == i ? 1 : 0;
  });
  for (int i = 0; i < 12; ++i) {
    auto f = ServerThread::frame(json{{"type", "mark"}, {"n", i}, {"pad", std::string(16 * 1024, 'm')}}.dump());
    s.run([&] { s.server().send_all(f); });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  reader.join();
  CHECK(marks == 12);
  const view::WebStats end = s.run([&] { return s.server().stats(); });
  CHECK(end.clients_dropped == 1);
  CHECK(end.clients_now == 1);
}

TEST_CASE("a paused browser gets no scene frames until it resumes", "[e2e]") {
  ServerThread s({});
  test::WsClient c(s.port());
  c.read_type("hello");
  c.write(R"({"pause": true})");
  // the pause is read before the frames below: wait until the server had a moment
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  for (int i = 1; i <= 5; ++i) {
    auto f = ServerThread::frame(scene(i));
    s.run([&] { s.server().send_scene(f); });
  }
  auto mark = ServerThread::frame(json{{"type", "mark"}}.dump());
  s.run([&] { s.server().send_all(mark); });
  // the next frame is the mark: no scene frame came before it
  int skipped = 0;
  c.read_type("mark", &skipped);
  CHECK(skipped == 0);
  c.write(R"({"pause": false})");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  auto f = ServerThread::frame(scene(6));
  s.run([&] { s.server().send_scene(f); });
  CHECK(c.read_type("scene")["seq"] == 6);
}

TEST_CASE("bad options are refused with their name", "[unit]") {
  view::WebOptions o;
  o.max_clients = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("max clients 0"));
  o = {};
  o.max_queued_bytes = 10;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("max queued bytes 10"));
  CHECK_THROWS_WITH(view::load_assets("/nonexistent-three"), Catch::Contains("libjs-three"));
}
