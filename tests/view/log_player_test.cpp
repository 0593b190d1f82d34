// The log player (view/log_player.hpp) on a sparkmonitor.log written by the real rcssserver3d
// 0.7.3 (tests/data/sparkmonitor_rcss073.log, see tests/data/README.md: a NAO walking in PlayOn,
// updates of the changed transforms only between full states every 3 s): its step from the game
// clock is the server's $monitorLoggerStep, a seek anywhere gives the scene that playing from the
// start gives, and playback keeps its speed; bad lines are reported with their numbers and left
// out while the rest plays.
#include "view/log_player.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/proto/transcript.hpp"

using namespace gs::view;

namespace {

const char* const kRealLog = "sparkmonitor_rcss073.log";

const BodyPose* torso(const SceneView& v) {
  if (v.robots.size() != 1 || v.robots[0].bodies.empty()) return nullptr;
  return &v.robots[0].bodies[0];
}

}  // namespace

TEST_CASE("the real server's log: every line a frame, 0.2 s apart by its game clock, a full state first", "[unit]") {
  const std::string text = gs::test::read_file(kRealLog);
  LogPlayer p(text);
  CHECK(p.problems().empty());
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  CHECK(p.frames() == lines);
  REQUIRE(p.frames() >= 20);
  CHECK(p.frame_info(0).full);
  CHECK(p.frame_info(0).line == 1);
  // $monitorLoggerStep = 0.2 in the server's spark.rb
  CHECK(p.step_source() == StepSource::game_time);
  CHECK(p.step() == Approx(0.2).margin(1e-9));
  CHECK(p.duration() == Approx(0.2 * static_cast<double>(p.frames() - 1)));
  // the real server writes full states when the scene changed and every 3 s, updates between
  std::size_t full = 0;
  for (std::size_t k = 0; k < p.frames(); ++k) full += p.frame_info(k).full ? 1 : 0;
  CHECK(full >= 2);
  CHECK(full < p.frames() / 4);
  // the robot is there, with its 12 bodies, and the ball
  p.seek(p.duration());
  REQUIRE(p.tracker().has_graph());
  const SceneView& v = p.tracker().view();
  REQUIRE(v.robots.size() == 1);
  CHECK(v.robots[0].bodies.size() == 12);
  CHECK(v.ball.has_value());
  CHECK(v.play_mode == "PlayOn");
}

TEST_CASE("a seek anywhere in the real server's log gives the scene that playing up to there gives", "[unit]") {
  LogPlayer played(gs::test::read_file(kRealLog));
  LogPlayer sought(gs::test::read_file(kRealLog));
  // NOTE: the real server's updates carry only the transforms that changed, so a scene reached
  // from a wrong starting point would keep stale bodies
  std::vector<SceneView> in_order;
  for (std::size_t k = 0; k < played.frames(); ++k) {
    played.seek_frame(k);
    in_order.push_back(played.tracker().view());
  }
  for (std::size_t k = played.frames(); k-- > 0;) {
    sought.seek(0.2 * static_cast<double>(k));
    REQUIRE(sought.frame() == k);
    CHECK(sought.tracker().view() == in_order[k]);
  }
  // the field is empty until the robot comes (line 13, frame 12), where the server creates it;
  // the trainer's move puts it at the trial's start (-10, 0) before PlayOn (line 23), and then it
  // walks: the torso moves by more than a metre in +x (the trial's f_dis was 1.66 m)
  for (std::size_t k = 0; k < 12; ++k) CHECK(in_order[k].robots.empty());
  std::size_t placed = 12;
  while (placed < 22 && !(torso(in_order[placed]) && std::abs(torso(in_order[placed])->pos[0] + 10.0) < 0.3 &&
                          std::abs(torso(in_order[placed])->pos[1]) < 0.3))
    ++placed;
  REQUIRE(placed < 22);
  const BodyPose* a = torso(in_order[placed]);
  const BodyPose* b = torso(in_order.back());
  REQUIRE(a != nullptr);
  REQUIRE(b != nullptr);
  INFO("torso from (" << a->pos[0] << ", " << a->pos[1] << ") to (" << b->pos[0] << ", " << b->pos[1] << ")");
  CHECK(b->pos[0] - a->pos[0] > 1.0);
  CHECK(b->pos[0] - a->pos[0] < 2.5);
  CHECK(std::abs(b->pos[1] - a->pos[1]) < 0.5);
  CHECK(played.misfits() == 0);
}

TEST_CASE("playback at a speed moves the log's time by wall time x speed and stops at the end", "[unit]") {
  LogPlayback playback(LogPlayer(gs::test::read_file(kRealLog)), "real.log");
  CHECK_FALSE(playback.playing());
  CHECK(playback.advance(1.0) == false);  // paused
  CHECK(playback.control(R"({"play":true,"speed":2})").empty());
  CHECK(playback.advance(0.5));  // 1 s of log
  CHECK(playback.player().time() == Approx(1.0).margin(1e-9));
  CHECK(playback.player().frame() == 5);
  CHECK(playback.control(R"({"speed":0.25})").empty());
  playback.advance(0.4);  // 0.1 s: still frame 5
  CHECK(playback.player().frame() == 5);
  playback.advance(0.4);  // 1.2 s
  CHECK(playback.player().frame() == 6);
  CHECK(playback.control(R"({"seek":2.5})").empty());
  CHECK(playback.player().frame() == 12);
  CHECK(playback.control(R"({"step":-1})").empty());
  CHECK(playback.player().frame() == 11);
  CHECK_FALSE(playback.playing());  // a frame step pauses
  // out of range or the wrong type: refused with the reason, nothing changes
  CHECK(playback.control(R"({"speed":16})").find("outside 0.25..8") != std::string::npos);
  CHECK(playback.control(R"({"seek":"x"})").find("seek") != std::string::npos);
  CHECK(playback.control("[1]") == "not a JSON object");
  CHECK(playback.speed() == 0.25);
  // to the end, where it stops; play there starts over
  CHECK(playback.control(R"({"play":true,"speed":8})").empty());
  playback.advance(1000.0);
  CHECK_FALSE(playback.playing());
  CHECK(playback.player().frame() + 1 == playback.player().frames());
  CHECK(playback.control(R"({"play":true})").empty());
  CHECK(playback.player().frame() == 0);
  // what the page gets
  const std::string j = playback.frame_json();
  CHECK(j.find(R"("type":"log")") != std::string::npos);
  CHECK(j.find(R"("step_source":"game time")") != std::string::npos);
}

TEST_CASE("a garbled and a truncated line are reported with their line numbers and the rest plays", "[unit]") {
  // the real log with line 3 garbled, line 6 cut in half and the last line cut short
  std::istringstream in(gs::test::read_file(kRealLog));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  REQUIRE(lines.size() >= 20);
  lines[2] = "((time 0.4)(play_mode 3))(RDS 0 1)((nd (SLT 1 0 zero 0";
  lines[5] = lines[5].substr(0, lines[5].size() / 2);
  lines.back() = lines.back().substr(0, 40);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  LogPlayer p(text);
  REQUIRE(p.problems().size() == 3);
  CHECK(p.problems()[0].line == 3);
  CHECK(p.problems()[1].line == 6);
  CHECK(p.problems()[2].line == lines.size());
  for (const auto& problem : p.problems()) CHECK_FALSE(problem.reason.empty());
  CHECK(p.frames() == lines.size() - 3);
  // the frames around them keep their own line numbers, and the last good frame plays
  CHECK(p.frame_info(2).line == 4);
  p.seek(p.duration());
  CHECK(p.tracker().has_graph());
  CHECK(p.tracker().view().robots.size() == 1);
}

TEST_CASE("a file with no monitor message is refused with a clear message", "[unit]") {
  CHECK_THROWS_WITH(LogPlayer("not a log\nat all\n"), Catch::Contains("line 1"));
  CHECK_THROWS_WITH(LogPlayer(""), Catch::Contains("empty"));
  CHECK_THROWS_WITH(LogPlayer::load("/nonexistent/sparkmonitor.log"), Catch::Contains("cannot read /nonexistent"));
  CHECK_THROWS_WITH(LogPlayer(gs::test::read_file(kRealLog), 0.0), Catch::Contains("--log-step"));
  // a given step wins over the game clock's
  LogPlayer p(gs::test::read_file(kRealLog), 0.04);
  CHECK(p.step_source() == StepSource::flag);
  CHECK(p.step() == 0.04);
}
