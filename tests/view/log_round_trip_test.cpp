// A walk recorded twice, by gaitswarm-sim's --monitor-log and by the agent's --monitor-log (its
// own monitor connection), and played back by gaitswarm-view's log player: every frame of both
// logs gives the robot's bodies and the ball exactly as the live monitor stream had them at the
// same game time, and the player's time runs with the game clock (0.2 s a line, as the real
// server's $monitorLoggerStep; the agent's lines within a cycle of it). The game runs in PlayOn so
// that each message carries its time.
#include "view/log_player.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <thread>

#include "agent/runtime/monitor_recorder.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"
#include "agent/runtime/trial.hpp"
#include "common/net/blocking_client.hpp"
#include "proto/monitor_messages.hpp"
#include "tests/support/sim_fixture.hpp"

using namespace gs;
using namespace std::chrono_literals;

namespace {

// a monitor on its own thread that keeps every message the server streams; it starts the game
// clock (PlayOn) first
class LiveMonitor {
 public:
  explicit LiveMonitor(unsigned short port) : client_("127.0.0.1", port, 3s) {
    client_.send("(playMode PlayOn)", 2s);
    thread_ = std::thread([this] {
      while (!stop_) {
        if (auto m = client_.try_receive(50ms)) messages_.push_back(std::move(*m));
      }
      // what is still on its way
      while (auto m = client_.try_receive(200ms)) messages_.push_back(std::move(*m));
    });
  }
  ~LiveMonitor() { finish(); }
  // stops reading and returns every message
  const std::vector<std::string>& finish() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return messages_;
  }

 private:
  net::BlockingClient client_;
  std::vector<std::string> messages_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

long key(double game_time) { return std::lround(game_time * 1000.0); }

// what a frame of the scene shows that the comparison is about
struct Shown {
  std::vector<view::RobotView> robots;
  std::optional<std::array<double, 3>> ball;
};

Shown shown(view::SceneTracker& t) { return {t.view().robots, t.view().ball}; }

}  // namespace

TEST_CASE("a walk recorded by gaitswarm-sim and by the agent plays back with the live stream's poses at its times",
          "[e2e]") {
  const auto dir = std::filesystem::temp_directory_path() / ("gs-log-round-trip-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string sim_log = (dir / "sim.log").string(), agent_log = (dir / "agent.log").string();

  sim::net::ServerOptions options = testing::training_server();
  options.monitor_log = sim_log;
  options.monitor_log_interval = 10;  // 0.2 s
  testing::SimFixture sim(options, testing::training_world());
  LiveMonitor live(sim.monitor_port());

  // a 4 s walk of the default gait, through the agent's recorder
  agent::runtime::SessionOptions so;
  so.port = sim.agent_port();
  so.team = "Test";
  agent::runtime::AgentSession session(so);
  agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 3s);
  agent::runtime::RecorderOptions ro;
  ro.monitor_port = sim.monitor_port();
  ro.path = agent_log;
  ro.interval_cycles = 10;
  std::uint64_t agent_lines = 0;
  {
    agent::runtime::MonitorRecorder recorder(session, ro);
    agent::runtime::TrialOptions trial;
    trial.duration = 4.0;
    const auto r = agent::runtime::run_trial(recorder, &trainer, agent::walk::gait_preset("default"), trial);
    REQUIRE(r.error.empty());
    CHECK(r.terms.f_dis > 0.3);  // it walked
    CHECK(recorder.skipped() == 0);
    agent_lines = recorder.lines();
  }
  const std::vector<std::string>& stream = live.finish();
  sim.stop();
  REQUIRE(stream.size() > 200);

  // the live stream folded as the view folds it: the scene at every game time after PlayOn
  std::map<long, Shown> live_at;
  view::SceneTracker tracker;
  for (const auto& text : stream) {
    auto m = proto::parse_monitor_message(text);
    REQUIRE(m.ok());
    REQUIRE(tracker.feed(m.value()) != view::FeedResult::need_full_state);
    if (m.value().header.time && *m.value().header.time > 0.0) live_at[key(*m.value().header.time)] = shown(tracker);
  }
  REQUIRE(live_at.size() > 150);

  for (const std::string& file : {sim_log, agent_log}) {
    INFO("log " << file);
    view::LogPlayer player = view::LogPlayer::load(file);
    CHECK(player.problems().empty());
    CHECK(player.frame_info(0).full);
    CHECK(player.step_source() == view::StepSource::game_time);
    CHECK(player.step() == Approx(0.2).margin(1e-9));
    if (file == agent_log) CHECK(player.frames() == agent_lines);
    int compared = 0;
    std::optional<std::pair<double, double>> first;  // player time, game time
    // every frame, in order and then from the end backwards (seeks from the last full state)
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < player.frames(); ++k) order.push_back(k);
    for (std::size_t k = player.frames(); k-- > 0;) order.push_back(k);
    for (std::size_t k : order) {
      player.seek_frame(k);
      const auto game = player.frame_info(k).game_time;
      if (!game || *game <= 0.0) continue;
      if (!first) first = {player.time(), *game};
      // NOTE: gaitswarm-sim writes its line in the cycle itself; the agent writes the newest
      // message that had come when its robot's cycle ended, which may be the cycle before
      CHECK(player.time() - first->first == Approx(*game - first->second).margin(file == sim_log ? 1e-6 : 0.02 + 1e-6));
      const auto it = live_at.find(key(*game));
      REQUIRE(it != live_at.end());
      const Shown got = shown(player.tracker());
      REQUIRE(got.robots.size() == 1);
      CHECK(got.robots == it->second.robots);
      CHECK(got.ball == it->second.ball);
      ++compared;
    }
    CHECK(compared >= 2 * 20);
  }
  std::filesystem::remove_all(dir);
}
