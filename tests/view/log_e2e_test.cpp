// gaitswarm-view --log as a process, end to end on 127.0.0.1 with ports chosen by the system,
// in Debian's chromium (the flags the README gives for WebGL): the real rcssserver3d's log
// (tests/data/sparkmonitor_rcss073.log) plays on the page, the time bar's pause stops the log's
// time, its speed and seek move it as asked, and the robot is drawn; a log with a garbled line
// plays all the same, the line named on the page and in the view's log.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/common/cluster_process.hpp"
#include "tests/proto/transcript.hpp"
#include "tests/view/chromium.hpp"
#include "tests/view/png_reader.hpp"
#include "tests/view/ws_client.hpp"

using namespace gs;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

// a child process ended (SIGTERM, then SIGKILL after 5 s) when it goes out of scope
using gs::test::Child;

// gaitswarm-view --log FILE on port 0; returns the HTTP port
unsigned short start_view(std::unique_ptr<Child>& view, const std::string& dir, const std::string& log_file) {
  view = std::make_unique<Child>(std::vector<std::string>{GS_VIEW_EXE, "--log", log_file, "--http", "127.0.0.1:0",
                                                          "--port-file", dir + "/view.port", "--fps", "30"},
                                 dir + "/view.log");
  return static_cast<unsigned short>(std::stoi(test::wait_port(dir + "/view.port")));
}

// evaluates `expression` until `ok` holds for its value or `seconds` pass; returns the last value
template <class F>
json wait_page(test::Chromium& b, const std::string& expression, double seconds, F ok) {
  json v;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    v = b.evaluate(expression);
    if (ok(v)) return v;
    std::this_thread::sleep_for(100ms);
  }
  return v;
}

const char* const kBar = "window.gsLogBar ? window.gsLogBar.state() : null";
const std::vector<std::string> kFlags = {"--use-angle=swiftshader", "--enable-unsafe-swiftshader"};

}  // namespace

TEST_CASE("gaitswarm-view --log plays the real server's log in chromium: pause, speed, seek", "[e2e]") {
  const std::string dir = test::fresh_dir("view-log");
  std::unique_ptr<Child> view;
  const unsigned short port = start_view(view, dir, test::data_path("sparkmonitor_rcss073.log"));
  test::Chromium browser(dir + "/chromium-profile", dir + "/chromium.log", kFlags);
  const int width = 1280, height = 720;
  browser.open("http://127.0.0.1:" + std::to_string(port) + "/?camera=-9,-3.5,1.8&target=-9,0,0.3", width, height);

  // playing: the log's time runs and the robot is drawn
  json bar = wait_page(browser, kBar, 20, [](const json& s) { return s.is_object() && s["time"] > 0.6; });
  INFO("bar: " << bar.dump());
  REQUIRE(bar.is_object());
  CHECK(bar["playing"] == true);
  CHECK(bar["frames"].get<int>() >= 20);
  CHECK(bar["problems"] == 0);
  const json page = wait_page(browser, "window.gsView.state()", 10, [](const json& s) { return s["robots"] == 1; });
  CHECK(page["webgl"] == true);
  CHECK(page["robots"] == 1);
  CHECK(page["bodies"] == 12);
  // the page knows it plays a log, and says which (not "connecting...")
  CHECK(page["mode"] == "log");
  CHECK_THAT(browser.evaluate("document.getElementById('link').textContent").get<std::string>(),
             Catch::Contains("sparkmonitor_rcss073.log"));

  // pause: the time stands
  browser.evaluate("document.getElementById('log-play').click(); true");
  bar = wait_page(browser, kBar, 5, [](const json& s) { return s["playing"] == false; });
  REQUIRE(bar["playing"] == false);
  const double paused_at = bar["time"].get<double>();
  std::this_thread::sleep_for(600ms);
  CHECK(browser.evaluate(kBar)["time"].get<double>() == paused_at);
  CHECK(browser.evaluate("document.getElementById('log-play').textContent").get<std::string>() == "play");

  // seek with the slider: the frame at or before 2.5 s (0.2 s apart: 2.4 s)
  browser.evaluate("const s = document.getElementById('log-seek'); s.value = '2.5';"
                   "s.dispatchEvent(new Event('change')); true");
  bar = wait_page(browser, kBar, 5, [](const json& s) { return std::abs(s["time"].get<double>() - 2.4) < 1e-6; });
  CHECK(bar["time"].get<double>() == Approx(2.4).margin(1e-6));
  CHECK(bar["frame"] == 12);
  CHECK(bar["line"] == 13);
  CHECK(bar["text"].get<std::string>().find("log 2.40 s") != std::string::npos);

  // 4x: the log's time runs four times the wall time. Measured on the frames the view sends
  // (a WebSocket client of the test's, which every browser's playback is shared with): the
  // page's own copy lags when software WebGL keeps chromium busy
  browser.evaluate("const v = document.getElementById('log-speed'); v.value = '4';"
                   "v.dispatchEvent(new Event('change')); true");
  wait_page(browser, kBar, 5, [](const json& s) { return s["speed"] == 4; });
  {
    test::WsClient c(port);
    browser.evaluate("document.getElementById('log-play').click(); true");
    json f;
    do f = c.read_type("log");
    while (f["playing"] != true);
    const auto t0 = std::chrono::steady_clock::now();
    const double from = f["time"].get<double>();
    double to = from, wall = 0.0;
    while (wall < 1.0 && f["playing"] == true) {
      f = c.read_type("log");
      to = f["time"].get<double>();
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    INFO("moved " << to - from << " s of log in " << wall << " s");
    CHECK(f["speed"] == 4);
    CHECK(to - from > 3.0 * wall - 0.3);
    CHECK(to - from < 4.0 * wall + 0.3);
  }
  std::ofstream(dir + "/view-log.png", std::ios::binary) << browser.screenshot();
  const test::Image img = test::decode_png(browser.screenshot());
  CHECK(img.width == width);

  view->stop();
  const std::string log = test::read_text(dir + "/view.log");
  CHECK(log.find("error [view]") == std::string::npos);
  CHECK(log.find("frames, 0.200 s apart (from the game clock)") != std::string::npos);
}

TEST_CASE("gaitswarm-view --log names a garbled line and plays the rest", "[e2e]") {
  const std::string dir = test::fresh_dir("view-log-bad");
  // the real log with its 4th line garbled
  std::istringstream in(test::read_file("sparkmonitor_rcss073.log"));
  std::ofstream out(dir + "/bad.log");
  int n = 0;
  for (std::string l; std::getline(in, l);) out << (++n == 4 ? "((time 0.6)(play_mode 3))(RDS 0 1)((nd (SLT 1 2" : l) << "\n";
  out.close();
  std::unique_ptr<Child> view;
  const unsigned short port = start_view(view, dir, dir + "/bad.log");
  test::Chromium browser(dir + "/chromium-profile", dir + "/chromium.log", kFlags);
  browser.open("http://127.0.0.1:" + std::to_string(port) + "/", 1000, 600);
  const json bar = wait_page(browser, kBar, 20, [](const json& s) { return s.is_object() && s["time"] > 1.0; });
  INFO("bar: " << bar.dump());
  REQUIRE(bar.is_object());
  CHECK(bar["problems"] == 1);
  CHECK(bar["frames"] == n - 1);
  const std::string shown = browser.evaluate("document.getElementById('log-problems').textContent").get<std::string>();
  CHECK(shown == "1 line left out (line 4)");
  CHECK(wait_page(browser, "window.gsView.state()", 10, [](const json& s) { return s["robots"] == 1; })["robots"] == 1);
  view->stop();
  CHECK(test::read_text(dir + "/view.log").find("line 4 left out") != std::string::npos);

  // a file that is no log at all: the view says so and exits 1
  std::ofstream(dir + "/junk.log") << "hello\n";
  test::Process p = test::spawn({GS_VIEW_EXE, "--log", dir + "/junk.log", "--http", "127.0.0.1:0"}, dir + "/junk.out");
  CHECK(test::wait_exit(p, 10) == 1);
  CHECK(test::read_text(dir + "/junk.out").find("no line of the log is a monitor message") != std::string::npos);
}
