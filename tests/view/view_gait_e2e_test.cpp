// gaitswarm-view with a simulator and an agent of its own, and runs compared, as processes on
// 127.0.0.1 with ports chosen by the system:
//  - --gait: the page in Debian's chromium (headless, with the flags README.md gives for WebGL)
//    shows the robot walking: its torso moves forward in the scene data, the simulation time
//    runs while the game time stands, a finished trial's speed is shown, the planned and the real
//    footsteps and the trail are drawn, and the chase camera frames the robot; Ctrl-C (SIGINT)
//    and a crash of the view (SIGKILL) leave no simulator behind;
//  - --run twice (and a run of an unknown format version): both curves in the page's data, the
//    config differences listed, the unreadable run named with its reason.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/common/cluster_process.hpp"
#include "tests/view/chromium.hpp"
#include "tests/view/png_reader.hpp"
#include "tests/view/ws_client.hpp"

using namespace gs;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

// the flags README.md gives for chromium headless: WebGL through SwiftShader
const std::vector<std::string> kWebGlFlags = {"--use-angle=swiftshader", "--enable-unsafe-swiftshader"};

// whether something listens on 127.0.0.1:port
bool listening(unsigned short port) {
  boost::asio::io_context io;
  test::tcp::socket s(io);
  boost::system::error_code ec;
  s.connect(test::tcp::endpoint(boost::asio::ip::address_v4::loopback(), port), ec);
  return !ec;
}

// waits up to `seconds` for nothing to listen on `port`
bool closes(unsigned short port, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (!listening(port)) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

// the process named `name` (its /proc comm) among those fuser finds on the TCP port, or -1
pid_t listener_named(unsigned short port, const std::string& name) {
  FILE* p = ::popen(("fuser -n tcp " + std::to_string(port) + " 2>/dev/null").c_str(), "r");
  if (!p) return -1;
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  ::pclose(p);
  std::istringstream in(out);
  for (long pid; in >> pid;) {
    std::string comm = test::read_text("/proc/" + std::to_string(pid) + "/comm");
    while (!comm.empty() && comm.back() == '\n') comm.pop_back();
    if (comm == name.substr(0, 15)) return static_cast<pid_t>(pid);
  }
  return -1;
}

test::Process start_view(const std::string& dir, std::vector<std::string> args) {
  std::vector<std::string> all = {GS_VIEW_EXE, "--http", "127.0.0.1:0", "--port-file", dir + "/view.port"};
  all.insert(all.end(), args.begin(), args.end());
  return test::spawn(all, dir + "/view.log");
}

// the own simulator's agent port, from the port file it writes in the work folder
unsigned short own_agent_port(const std::string& work) {
  const std::string ports = test::wait_port(work + "/sim.port", 20);
  return static_cast<unsigned short>(std::stoi(ports.substr(0, ports.find(' '))));
}

}  // namespace

TEST_CASE("gaitswarm-view --gait walks the gait on its own simulator, in chromium", "[e2e]") {
  const std::string dir = test::fresh_dir("view-gait");
  const std::string work = dir + "/own";
  // from the source folder, as README.md's command is typed (the page shows the path as given)
  std::filesystem::current_path(GS_SOURCE_DIR);
  test::Process view = start_view(dir, {"--gait", "configs/gaits/forward_fast.json", "--sim-exe", GS_SIM_EXE,
                                        "--agent-exe", GS_AGENT_EXE, "--work-dir", work, "--trial-duration", "6"});
  const unsigned short port = static_cast<unsigned short>(std::stoi(test::wait_port(dir + "/view.port", 20)));
  const unsigned short agent_port = own_agent_port(work);
  {
    test::WsClient c(port);
    CHECK(c.read_type("hello")["mode"] == "gait");
  }

  test::Chromium browser(dir + "/chromium-profile", dir + "/chromium.log", kWebGlFlags);
  const int width = 1280, height = 720;
  browser.open("http://127.0.0.1:" + std::to_string(port) + "/", width, height);
  // the robot walking: the torso's x while the first trial walks, then a finished trial
  json st;
  // the torso's x at the first look in each trial, and the most it went forward in one trial
  std::map<int, double> first_x;
  double forward = 0.0;
  const auto end = std::chrono::steady_clock::now() + 120s;
  while (std::chrono::steady_clock::now() < end) {
    st = browser.evaluate("window.gsView ? window.gsView.state() : null");
    if (st.is_object() && !st["webgl"].get<bool>()) break;
    if (st.is_object() && st["torso"].is_array() && st["own"].is_object() && st["own"]["phase"] == "walking") {
      const double x = st["torso"][0].get<double>();
      const int trial = st["own"]["trial"].get<int>();
      if (!first_x.count(trial)) first_x[trial] = x;
      forward = std::max(forward, x - first_x[trial]);
    }
    // NOTE: between two trials the robot leaves and comes back, and the chase camera takes it up
    // again a moment later: the camera is checked on a state where the page follows it, with the
    // robot on its feet (a clean clone's CI read it while the trainer held the torso 1.48 m up at
    // the placement, the camera 1.8 m off at its reset pose: "following" by distance alone)
    const bool following = st.is_object() && st["camera"].is_array() && st["torso"].is_array() &&
                           st["torso"][2].get<double>() > 0.2 && st["torso"][2].get<double>() < 0.7 &&
                           std::hypot(st["camera"][0].get<double>() - st["torso"][0].get<double>(),
                                      st["camera"][1].get<double>() - st["torso"][1].get<double>()) < 3.0;
    if (st.is_object() && st["own"].is_object() && st["own"]["finished"].get<int>() >= 1 && st["planned"].get<int>() > 0 &&
        st["footprints"].get<int>() >= 6 && st["trail"].get<int>() > 60 && forward > 1.0 && following)
      break;
    std::this_thread::sleep_for(200ms);
  }
  INFO("page state: " << st.dump() << "; the torso went " << forward << " m forward in one trial");
  REQUIRE(st.is_object());
  REQUIRE(st["webgl"] == true);
  CHECK(st["mode"] == "gait");
  CHECK(st["link"] == "connected");
  // forward_fast walks about 0.9 m/s: over a metre within the 6 s of a trial
  CHECK(forward > 1.0);
  REQUIRE(st["own"].is_object());
  CHECK(st["own"]["finished"].get<int>() >= 1);
  CHECK(st["own"]["last_speed"].get<double>() > 0.5);
  // the clocks apart: the server's time runs, the game time stands at 0 (BeforeKickOff)
  CHECK(st["sim_time"].get<double>() > 2.0);
  CHECK(st["game_time"].get<double>() == 0.0);
  const std::string clock = browser.evaluate("document.getElementById('clock').innerText").get<std::string>();
  CHECK(clock.find("sim ") == 0);
  CHECK(clock.find("game 0.00 s") != std::string::npos);
  const std::string figures = browser.evaluate("document.getElementById('own').innerText").get<std::string>();
  CHECK(figures.find(" m/s") != std::string::npos);
  CHECK(figures.find("falls") != std::string::npos);
  // the trail, the plan and the real footsteps
  CHECK(st["trail"].get<int>() > 20);
  CHECK(st["planned"].get<int>() > 4);
  CHECK(st["footprints"].get<int>() >= 4);
  // the chase camera: within a few metres of the torso, above it
  REQUIRE(st["camera"].is_array());
  const double dx = st["camera"][0].get<double>() - st["torso"][0].get<double>();
  const double dy = st["camera"][1].get<double>() - st["torso"][1].get<double>();
  const double dz = st["camera"][2].get<double>() - st["torso"][2].get<double>();
  CHECK(std::hypot(dx, dy, dz) < 3.0);
  CHECK(dz > 0.3);
  CHECK(dx < 0.0);  // behind a robot walking towards +x

  // the robot well visible: its blue torso and white limbs fill a good part of the stage
  std::ofstream(dir + "/view.png", std::ios::binary) << browser.screenshot();
  browser.evaluate("document.getElementById('labels').style.visibility = 'hidden'; true");
  std::this_thread::sleep_for(100ms);
  const test::Image img = test::decode_png(browser.screenshot());
  long blue = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width - 360; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (p[2] > 80 && p[1] < 0.68 * p[2] && p[0] < 0.45 * p[2]) ++blue;
    }
  }
  INFO("blue torso pixels " << blue);
  CHECK(blue > 1000);  // the whole-field view of view_e2e_test has about 150 for a torso

  // Ctrl-C: the view ends its simulator and agent and exits 0
  REQUIRE(listening(agent_port));
  ::kill(view.pid, SIGINT);
  CHECK(test::wait_exit(view, 10) == 0);
  CHECK(closes(agent_port, 3));
  const std::string log = test::read_text(dir + "/view.log");
  CHECK(log.find("error [view]") == std::string::npos);
}

TEST_CASE("a view that crashes takes its simulator with it", "[e2e]") {
  const std::string dir = test::fresh_dir("view-gait-crash");
  const std::string work = dir + "/own";
  test::Process view = start_view(dir, {"--gait", GS_SOURCE_DIR "/configs/gaits/forward_fast.json", "--sim-exe", GS_SIM_EXE,
                                        "--agent-exe", GS_AGENT_EXE, "--work-dir", work});
  const unsigned short agent_port = own_agent_port(work);
  REQUIRE(listening(agent_port));
  test::kill_process(view, SIGKILL);
  CHECK(closes(agent_port, 5));
}

TEST_CASE("a simulator that dies is reported and started again", "[e2e]") {
  const std::string dir = test::fresh_dir("view-gait-restart");
  const std::string work = dir + "/own";
  test::Process view = start_view(dir, {"--gait", GS_SOURCE_DIR "/configs/gaits/forward_fast.json", "--sim-exe", GS_SIM_EXE,
                                        "--agent-exe", GS_AGENT_EXE, "--work-dir", work});
  const unsigned short port = static_cast<unsigned short>(std::stoi(test::wait_port(dir + "/view.port", 20)));
  const unsigned short agent_port = own_agent_port(work);
  test::WsClient c(port);
  // the simulator killed under the view: the page hears why, and a new one walks the gait on
  json own;
  do own = c.read_type("own");
  while (own["phase"] != "walking");
  std::filesystem::remove(work + "/sim.port");
  const pid_t sim = listener_named(agent_port, "gaitswarm-sim");
  REQUIRE(sim > 0);
  ::kill(sim, SIGKILL);
  bool reported = false, again = false;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end && !again) {
    own = c.read_type("own");
    if (own["detail"].get<std::string>().find("the simulator was killed by signal 9") != std::string::npos) reported = true;
    again = reported && own["phase"] == "walking";
  }
  INFO(own.dump());
  CHECK(reported);
  CHECK(again);
  CHECK(listening(agent_port));
  ::kill(view.pid, SIGTERM);
  CHECK(test::wait_exit(view, 10) == 0);
}

TEST_CASE("gaitswarm-view --run twice compares the runs, in chromium", "[e2e]") {
  const std::string dir = test::fresh_dir("view-compare");
  // two runs that differ in their seed and particles, and one from before the sign change
  const auto write_run = [&](const std::string& name, int seed, int particles, double scale) {
    const std::string run = dir + "/" + name;
    std::filesystem::create_directories(run);
    std::ofstream(run + "/run_config.json")
        << json{{"swarms", 2}, {"particles", particles}, {"seed", seed}, {"objective", "walk_forward"}}.dump();
    std::ofstream h(run + "/history.jsonl");
    for (int i = 1; i <= 6; ++i)
      h << json{{"round", i}, {"evaluations", 2 * particles * i}, {"quantity", "F"}, {"sense", "maximised"},
                {"gbest_fitness", scale * std::log(1.0 + i)}, {"gbest_F", scale * std::log(1.0 + i)},
                {"lbest_fitness", {1.0, 1.0}}, {"seconds", 40.0 * i}}.dump()
        << "\n";
    return run;
  };
  const std::string a = write_run("pclpso-s1", 1, 4, 3.0), b = write_run("cmaes-s2", 2, 8, 3.5);
  const std::string old = dir + "/walk_fast";
  std::filesystem::create_directories(old);
  // a history of a format version this view does not know (a newer gaitswarm's): named, not drawn
  std::ofstream(old + "/history.jsonl")
      << R"({"format":{"name":"gaitswarm.history","version":99},"round":1,"evaluations":12,"gbest_fitness":1.35,"seconds":30})"
      << "\n";
  test::Process view = start_view(dir, {"--run", a, "--run", b, "--run", old});
  const unsigned short port = static_cast<unsigned short>(std::stoi(test::wait_port(dir + "/view.port", 20)));
  {
    test::WsClient c(port);
    CHECK(c.read_type("hello")["mode"] == "compare");
    const json f = c.read_type("compare");
    REQUIRE(f["runs"].size() == 3);
    CHECK(f["runs"][0]["rows"].size() == 6);
    CHECK(f["runs"][1]["rows"].size() == 6);
    CHECK(f["runs"][2]["problem"].is_string());
    json keys = json::array();
    for (const auto& d : f["differences"]) keys.push_back(d["key"]);
    CHECK(keys == json({"particles", "seed"}));
  }
  test::Chromium browser(dir + "/chromium-profile", dir + "/chromium.log", kWebGlFlags);
  browser.open("http://127.0.0.1:" + std::to_string(port) + "/", 1280, 720);
  json cmp;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < end) {
    cmp = browser.evaluate("window.gsView && window.gsView.compare() && window.gsView.compare().runs.length ? window.gsView.compare() : null");
    if (cmp.is_object()) break;
    std::this_thread::sleep_for(200ms);
  }
  INFO(cmp.dump());
  REQUIRE(cmp.is_object());
  CHECK(cmp["runs"][0]["points"] == 6);
  CHECK(cmp["runs"][1]["points"] == 6);
  CHECK(cmp["runs"][2]["points"] == 0);
  CHECK(cmp["differences"] == 2);
  CHECK(cmp["problems"] == 1);
  const std::string panel = browser.evaluate("document.getElementById('compare').innerText").get<std::string>();
  CHECK(panel.find("particles") != std::string::npos);
  CHECK(panel.find("version 99 is newer") != std::string::npos);
  // wall time on x, chosen on the page
  browser.evaluate("const s = document.getElementById('compare-x'); s.value = 'seconds'; s.onchange(); true");
  CHECK(browser.evaluate("window.gsView.compare().x").get<std::string>() == "seconds");
  std::ofstream(dir + "/view-compare.png", std::ios::binary) << browser.screenshot();
  ::kill(view.pid, SIGTERM);
  CHECK(test::wait_exit(view, 10) == 0);
}
