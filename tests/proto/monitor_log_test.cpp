// Monitor logs (proto/monitor_log.hpp): lines and their numbers, the real server's rule for full
// lines, and a stream recorded from the real rcssserver3d's monitor port (monitor.txt: a full
// state, then updates of the changed transforms only) turned into log lines that give the same
// poses as the stream.
#include "proto/monitor_log.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "tests/proto/transcript.hpp"

using namespace gs::proto;

namespace {

// every mesh's world pose of a stream of messages folded as a monitor folds them
struct Folded {
  SceneGraph graph;
  bool any = false;
  void feed(const MonitorMessage& m) {
    if (!m.scene) return;
    if (m.scene->full) {
      graph = *m.scene;
      any = true;
    } else {
      REQUIRE(any);
      REQUIRE_FALSE(apply_scene_update(graph, *m.scene).has_value());
    }
  }
};

MonitorMessage parsed(std::string_view text) {
  auto m = parse_monitor_message(text);
  INFO((m ? "" : m.error().message()));
  REQUIRE(m.ok());
  return std::move(m).value();
}

}  // namespace

TEST_CASE("log lines keep their numbers in the file, without empty lines and CRs", "[unit]") {
  const auto lines = split_log_lines("((time 0))(RSG 0 1)()\r\n\n((time 0.2))\nlast without a break");
  REQUIRE(lines.size() == 3);
  CHECK(lines[0].number == 1);
  CHECK(lines[0].text == "((time 0))(RSG 0 1)()");
  CHECK(lines[1].number == 3);
  CHECK(lines[1].text == "((time 0.2))");
  CHECK(lines[2].number == 4);
  CHECK(lines[2].text == "last without a break");
  CHECK(split_log_lines("").empty());
  CHECK(split_log_lines("\n\n").empty());
}

TEST_CASE("a full line first, when the scene's shape changes and once more than 3 s passed", "[unit]") {
  // lines every 0.2 s as $monitorLoggerStep; MonitorLogger: full when `mTime - last > 3.0`
  LogSchedule s;
  std::vector<int> full_at;
  for (int k = 0; k <= 40; ++k) {
    const std::uint64_t shape = k < 22 ? 0 : 1;  // a robot joins at 4.4 s
    if (s.full_line(0.2 * k, shape)) full_at.push_back(k);
  }
  // 0 s; 3.2 s (3.0 - 0 is not above 3); 4.4 s (the robot); 7.6 s (4.4 + 3.2)
  CHECK(full_at == std::vector<int>{0, 16, 22, 38});
}

TEST_CASE("the real server's monitor stream as log lines gives the stream's poses", "[unit]") {
  // monitor.txt: message 1 is the full state, 2-50 updates of what changed (a robot joins at 4)
  const auto stream = gs::test::read_transcript("monitor.txt", "S2M");
  StreamLog log;
  Folded live, replayed;
  CHECK(log.line(0.0).empty());  // nothing before the first full state
  int lines = 0, full_lines = 0;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    const MonitorMessage m = parsed(stream[i].message);
    live.feed(m);
    REQUIRE_FALSE(log.feed(stream[i].message).has_value());
    CHECK(log.ready());
    // a line after every 5th message (0.2 s of the real server's 0.04 s monitor step)
    if ((i + 1) % 5 != 0) continue;
    const std::string text = log.line(0.2 * (lines + 1));
    ++lines;
    const MonitorMessage line = parsed(text);
    if (line.scene->full) ++full_lines;
    replayed.feed(line);
    // the same meshes at the same places as the stream so far, and the header's clock
    const auto want = mesh_poses(live.graph), got = mesh_poses(replayed.graph);
    REQUIRE(got.size() == want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      CHECK(got[k].mesh == want[k].mesh);
      for (int e = 0; e < 16; ++e) CHECK(got[k].world[e] == Approx(want[k].world[e]).margin(1e-9));
    }
    CHECK(line.header.time == m.header.time);
  }
  CHECK(lines == 10);
  CHECK(full_lines == 1);  // 2 s of stream: the first line only
}

TEST_CASE("a stream log reports an update before any full state and garbage, and goes on", "[unit]") {
  const auto stream = gs::test::read_transcript("monitor.txt", "S2M");
  StreamLog log;
  const auto early = log.feed(stream[5].message);
  REQUIRE(early.has_value());
  CHECK(early->reason.find("before any full state") != std::string::npos);
  REQUIRE(log.feed("((time 1)(RSG 0 1)((nd TRF (SLT 1 2").has_value());
  CHECK_FALSE(log.ready());
  REQUIRE_FALSE(log.feed(stream[0].message).has_value());
  CHECK(log.ready());
  CHECK(parsed(log.line(0.2)).scene->full);
}

TEST_CASE("a --monitor-log-step is a whole number of 0.02 s cycles", "[unit][monitor]") {
  CHECK(gs::proto::monitor_log_cycles(gs::proto::kMonitorLogStep) == 10);  // rcssserver3d's 0.2 s
  CHECK(gs::proto::monitor_log_cycles(0.02) == 1);
  CHECK(gs::proto::monitor_log_cycles(2000.0) == 100000);
  CHECK_THROWS_WITH(gs::proto::monitor_log_cycles(0.03), Catch::Contains("multiple of the 0.02 s cycle"));
  CHECK_THROWS_WITH(gs::proto::monitor_log_cycles(0.0), Catch::Contains("--monitor-log-step"));
  CHECK_THROWS(gs::proto::monitor_log_cycles(std::nan("")));
}
