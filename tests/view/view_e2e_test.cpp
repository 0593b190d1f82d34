// gaitswarm-view as a process, end to end on 127.0.0.1 with ports chosen by the system:
//  - against a stand-in monitor that replays the real rcssserver3d's recording, drops the
//    connection and then sends an update before any full state (the view reconnects and asks);
//  - against a running gaitswarm-sim with two robots standing: the WebSocket's frames hold both
//    robots posed as standing NAOs, and Debian's chromium renders the page: the screenshot shows
//    the field and both teams' robots.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <memory>
#include <thread>

#include "proto/framing.hpp"
#include "tests/common/cluster_process.hpp"
#include "tests/proto/transcript.hpp"
#include "tests/view/chromium.hpp"
#include "tests/view/png_reader.hpp"
#include "tests/view/ws_client.hpp"

using namespace gs;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

// a monitor port that replays monitor.txt (see the file comment)
class FakeMonitor {
 public:
  FakeMonitor() : acceptor_(io_, test::tcp::endpoint(boost::asio::ip::address_v4::loopback(), 0)) {
    messages_ = test::read_transcript("monitor.txt", "S2M");
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeMonitor() {
    stop_ = true;
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    thread_.join();
  }
  [[nodiscard]] unsigned short port() const { return acceptor_.local_endpoint().port(); }
  std::atomic<bool> drop{false};
  std::atomic<bool> saw_reqfullstate{false};
  std::atomic<int> connections{0};

 private:
  void send(test::tcp::socket& s, int seq) {
    const std::string f = proto::encode_frame(messages_.at(static_cast<std::size_t>(seq - 1)).message);
    boost::asio::write(s, boost::asio::buffer(f));
  }
  void serve() {
    try {
      // first connection: the recording as it came, then its last update over and over
      test::tcp::socket a = acceptor_.accept();
      ++connections;
      for (int seq = 1; seq <= 50; ++seq) send(a, seq);
      while (!drop && !stop_) {
        send(a, 50);
        std::this_thread::sleep_for(20ms);
      }
      a.close();
      // second connection: an update first, which the view cannot apply, so it asks for the full state
      test::tcp::socket b = acceptor_.accept();
      ++connections;
      send(b, 10);
      test::set_receive_timeout(b, 5000ms);
      proto::FrameDecoder decoder;
      std::array<char, 4096> buf{};
      while (!saw_reqfullstate && !stop_) {
        boost::system::error_code ec;
        const std::size_t n = b.read_some(boost::asio::buffer(buf), ec);
        if (ec) return;
        std::string_view chunk(buf.data(), n);
        while (!chunk.empty()) {
          const auto r = decoder.feed(chunk);
          chunk.remove_prefix(r.consumed);
          if (r.status == proto::FrameStatus::complete && r.payload.find("(reqfullstate)") != std::string_view::npos)
            saw_reqfullstate = true;
          if (r.status == proto::FrameStatus::bad) return;
        }
      }
      send(b, 4);
      for (int seq = 5; !stop_; seq = seq == 50 ? 5 : seq + 1) {
        send(b, seq);
        std::this_thread::sleep_for(20ms);
      }
    } catch (const std::exception&) {
      // the acceptor closed at the end of the test, or the view went away
    }
  }

  boost::asio::io_context io_;
  test::tcp::acceptor acceptor_;
  std::vector<test::Recorded> messages_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

// a child process that is ended when it goes out of scope, also when a check fails: SIGTERM,
// then SIGKILL after 5 s
using gs::test::Child;

// gaitswarm-view on port 0 with its log in `dir`
std::unique_ptr<Child> start_view(const std::string& dir, unsigned short monitor_port, const std::string& run_dir = "") {
  std::vector<std::string> args = {GS_VIEW_EXE, "--sim", "127.0.0.1:" + std::to_string(monitor_port), "--http",
                                   "127.0.0.1:0", "--port-file", dir + "/view.port", "--fps", "30"};
  if (!run_dir.empty()) {
    args.emplace_back("--run");
    args.push_back(run_dir);
  }
  return std::make_unique<Child>(args, dir + "/view.log");
}

const json* robot(const json& scene, const std::string& side, int unum) {
  for (const auto& r : scene["robots"])
    if (r["side"] == side && r["unum"] == unum) return &r;
  return nullptr;
}

const json* body(const json& robot, const std::string& name) {
  for (const auto& b : robot["bodies"])
    if (b[0] == name) return &b;
  return nullptr;
}

// reads scene frames until `ok` holds for one (true) or `seconds` pass (false)
template <class F>
bool wait_scene(test::WsClient& c, double seconds, F ok, json* last = nullptr) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    const json f = c.read_type("scene");
    if (last) *last = f;
    if (ok(f)) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("gaitswarm-view streams the real server's recorded scene, reconnects, and asks for a full state", "[e2e]") {
  const std::string dir = test::fresh_dir("view-fake");
  FakeMonitor monitor;
  const auto view = start_view(dir, monitor.port());
  const unsigned short port = static_cast<unsigned short>(std::stoi(test::wait_port(dir + "/view.port")));
  test::WsClient c(port);

  const json hello = c.read_type("hello");
  CHECK(hello["sim"] == "127.0.0.1:" + std::to_string(monitor.port()));
  CHECK(hello["models"]["0"]["torso"]["shape"] == "box");

  // the recording's robot: left 1 of team Probe, 12 bodies, moved by a trainer to (-6, 1, 0.4) in message 38
  json scene;
  REQUIRE(wait_scene(c, 10, [](const json& f) { return f["robots"].size() == 1; }, &scene));
  const json* r = robot(scene, "left", 1);
  REQUIRE(r != nullptr);
  CHECK((*r)["team"] == "Probe");
  CHECK((*r)["bodies"].size() == 12);
  const json* torso = body(*r, "torso");
  REQUIRE(torso != nullptr);
  CHECK_THAT((*torso)[1].get<double>(), Catch::Matchers::WithinAbs(-6.0, 1e-4));
  CHECK_THAT((*torso)[2].get<double>(), Catch::Matchers::WithinAbs(1.0, 1e-4));
  CHECK_THAT((*torso)[3].get<double>(), Catch::Matchers::WithinAbs(0.4, 1e-4));
  CHECK(scene["field"]["length"] == 30);
  CHECK(scene["ball"][2].get<double>() > 0.04);

  // the connection drops: the page hears of it, the view connects again and asks for the full state
  monitor.drop = true;
  CHECK(c.read_type("status")["monitor"] == "lost");
  json status;
  do status = c.read_type("status");
  while (status["monitor"] != "connected");
  REQUIRE(wait_scene(c, 10, [](const json& f) { return f["robots"].size() == 1; }));
  CHECK(monitor.saw_reqfullstate);
  CHECK(monitor.connections == 2);

  view->stop();
  const std::string log = test::read_text(dir + "/view.log");
  CHECK(log.find("monitor: the server closed the connection; trying again") != std::string::npos);
  CHECK(log.find("error [view]") == std::string::npos);
}

TEST_CASE("gaitswarm-view refuses a bad command line with a clear message", "[e2e]") {
  const std::string dir = test::fresh_dir("view-args");
  test::Process p = test::spawn({GS_VIEW_EXE, "--http", "127.0.0.1:0"}, dir + "/a.log");
  CHECK(test::wait_exit(p, 10) == 1);
  CHECK(test::read_text(dir + "/a.log").find("--sim HOST:PORT is required") != std::string::npos);
  p = test::spawn({GS_VIEW_EXE, "--sim", "127.0.0.1", "--http", "127.0.0.1:0"}, dir + "/b.log");
  CHECK(test::wait_exit(p, 10) == 1);
  CHECK(test::read_text(dir + "/b.log").find("--sim") != std::string::npos);
  p = test::spawn({GS_VIEW_EXE, "--sim", "127.0.0.1:3200", "--http", "127.0.0.1:0", "--fps", "0"}, dir + "/c.log");
  CHECK(test::wait_exit(p, 10) == 1);
  CHECK(test::read_text(dir + "/c.log").find("--fps 0") != std::string::npos);
}

TEST_CASE("a running gaitswarm-sim with two robots standing, in the frames and in chromium", "[e2e]") {
  const std::string dir = test::fresh_dir("view-sim");
  // a run folder whose client log says particle 0/1 drives robot left 1
  const std::string run = dir + "/run";
  std::filesystem::create_directories(run + "/logs");
  std::ofstream(run + "/logs/client-0-1.log")
      << "2026-01-01 10:00:00.000 info  [client] client 0/1 joined\n"
         "2026-01-01 10:00:10.000 info  [client] trial 3 as robot left 1: F 12.5, speed 0.2000 m/s, walked 10.00 s\n";
  {
    std::ofstream h(run + "/history.jsonl");
    for (int i = 1; i <= 3; ++i)
      h << json{{"round", i}, {"evaluations", 8 * i}, {"gbest_fitness", -4.0 * i}, {"gbest_F", 4.0 * i},
                {"lbest_fitness", {-4.0 * i, -3.0 * i}}, {"seconds", 20.0 * i}}.dump()
        << "\n";
  }

  // the simulator in real time (50 cycles per second) and two robots standing, one per team
  Child sim({GS_SIM_EXE, "--agent-port", "0", "--monitor-port", "0", "--port-file", dir + "/sim.port",
                                   "--no-robot-collisions", "--sense-mypos", "--log-level", "warn"},
                                  dir + "/sim.log");
  const std::string ports = test::wait_port(dir + "/sim.port");
  const std::string agent_port = ports.substr(0, ports.find(' '));
  const unsigned short monitor_port = static_cast<unsigned short>(std::stoi(ports.substr(ports.find(' ') + 1)));
  Child left({GS_AGENT_EXE, "stand", "--async", "--port", agent_port, "--monitor-port",
                                    std::to_string(monitor_port), "--team", "gaitswarm", "--x", "-0.6", "--y", "0.3"},
                                   dir + "/left.log");
  // the second team joins once the first stands (its first status line): it plays on the right
  REQUIRE(test::wait_lines(dir + "/left.log", 1, 15));
  Child right({GS_AGENT_EXE, "stand", "--async", "--port", agent_port, "--monitor-port",
                                     std::to_string(monitor_port), "--team", "rivals", "--x", "0.6", "--y", "-0.3"},
                                    dir + "/right.log");
  const auto view = start_view(dir, monitor_port, run);
  const unsigned short port = static_cast<unsigned short>(std::stoi(test::wait_port(dir + "/view.port")));

  {
    test::WsClient c(port);
    CHECK(c.read_type("hello")["run"] == run);
    const json progress = c.read_type("run");
    CHECK(progress["rows"].size() == 3);
    CHECK(progress["walk"] == true);
    // both robots placed and standing: torso centre 0.3-0.45 m up, feet on the ground, upright
    json scene;
    const bool standing = wait_scene(c, 20, [](const json& f) {
      if (f["robots"].size() != 2 || !robot(f, "left", 1) || !robot(f, "right", 1)) return false;
      for (const auto& r : f["robots"]) {
        const json* t = body(r, "torso");
        const json* foot = body(r, "lfoot");
        if (!t || !foot || (*t)[3] < 0.3 || (*t)[3] > 0.45 || (*foot)[3] > 0.06) return false;
        if (std::abs((*t)[2].get<double>()) > 0.5) return false;  // still where it was created (y = -1)
      }
      return true;
    }, &scene);
    INFO(scene.dump());
    REQUIRE(standing);
    const json* l = robot(scene, "left", 1);
    const json* r = robot(scene, "right", 1);
    REQUIRE(l != nullptr);
    REQUIRE(r != nullptr);
    CHECK((*l)["team"] == "gaitswarm");
    CHECK((*r)["team"] == "rivals");
    CHECK((*l)["bodies"].size() == 12);
    CHECK((*r)["bodies"].size() == 12);
    CHECK_THAT((*body(*l, "torso"))[1].get<double>(), Catch::Matchers::WithinAbs(-0.6, 0.1));
    CHECK_THAT((*body(*r, "torso"))[2].get<double>(), Catch::Matchers::WithinAbs(-0.3, 0.1));
    // the particle label of the robot its client log names
    REQUIRE((*l).contains("particle"));
    CHECK((*l)["particle"]["swarm"] == 0);
    CHECK((*l)["particle"]["client"] == 1);
    CHECK((*l)["particle"]["F"] == 12.5);
    CHECK(!(*r).contains("particle"));
  }

  // the page in a real browser, the camera close to the two robots
  {
    const std::vector<std::string> flags = {"--use-angle=swiftshader", "--enable-unsafe-swiftshader"};
    test::Chromium browser(dir + "/chromium-profile", dir + "/chromium.log", flags);
    const int width = 1280, height = 720;
    browser.open("http://127.0.0.1:" + std::to_string(port) + "/?camera=0,-4.2,2.2&target=0,0,0.25", width, height);
    json st;
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < end) {
      st = browser.evaluate("window.gsView ? window.gsView.state() : null");
      if (st.is_object() && (!st["webgl"].get<bool>() || (st["robots"] == 2 && st["rendered"] >= 2 && st["rows"] == 3 &&
                                                          st["frames"]["scene"] >= 5)))
        break;
      std::this_thread::sleep_for(200ms);
    }
    INFO("page state: " << st.dump());
    REQUIRE(st.is_object());
    REQUIRE(st["webgl"] == true);
    CHECK(st["robots"] == 2);
    CHECK(st["bodies"] == 24);
    CHECK(st["rows"] == 3);
    CHECK(st["link"] == "connected");
    // the labels name the robots and the particle
    const std::string labels = browser.evaluate("document.getElementById('labels').innerText").get<std::string>();
    CHECK(labels.find("L1 gaitswarm") != std::string::npos);
    CHECK(labels.find("R1 rivals") != std::string::npos);
    CHECK(labels.find("swarm 0 · particle 1") != std::string::npos);

    // with the labels kept, for people to look at; without, for the pixel counts
    std::ofstream(dir + "/view.png", std::ios::binary) << browser.screenshot();
    browser.evaluate("document.getElementById('labels').style.visibility = 'hidden'; true");
    std::this_thread::sleep_for(100ms);
    const test::Image img = test::decode_png(browser.screenshot());
    REQUIRE(img.width == width);
    REQUIRE(img.height == height);
    // the panel's own background (view.css #121a15) where nothing is drawn: the decoder reads true
    const std::uint8_t* corner = img.at(width - 4, height - 4);
    CHECK(int(corner[0]) == 0x12);
    CHECK(int(corner[1]) == 0x1a);
    CHECK(int(corner[2]) == 0x15);

    // the 3D stage: grass green, the left team's blue torso, the right team's red torso
    const int stage_width = width - 360;
    long green = 0, blue = 0, red = 0, bright = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < stage_width; ++x) {
        const std::uint8_t* p = img.at(x, y);
        const int R = p[0], G = p[1], B = p[2];
        if (G > 60 && G > R + 25 && G > B + 25) ++green;
        // NOTE: lit by the page's white and green-tinged lights; the ball (orange) has G > 0.5 R,
        // the right goal's blue G > 0.7 B
        if (B > 80 && G < 0.68 * B && R < 0.45 * B) ++blue;
        if (R > 90 && G < 0.45 * R && B < 0.45 * R) ++red;
        if (R > 200 && G > 200 && B > 200) ++bright;  // white lines and the robots' white bodies
      }
    }
    const double stage = static_cast<double>(stage_width) * height;
    INFO("green " << green << ", blue " << blue << ", red " << red << ", bright " << bright << " of " << stage);
    CHECK(green > 0.3 * stage);
    CHECK(blue > 150);
    CHECK(red > 150);
    CHECK(bright > 300);
  }

  view->stop();
  CHECK(test::read_text(dir + "/view.log").find("error [view]") == std::string::npos);
}
