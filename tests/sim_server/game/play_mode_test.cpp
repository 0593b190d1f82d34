// Play modes against the real server: the names and order of the monitor's play_modes list as
// recorded (tests/data/monitor.txt), the modes in which a beam acts (rcssserver3d 0.7.3
// plugin/soccer/beameffector/beameffector.cpp: BeforeKickOff, Goal_Left, Goal_Right) and the
// modes in which the game clock runs (gamestateaspect.cpp, GameStateAspect::Update: all but
// BeforeKickOff and GameOver).
#include "sim_server/game/play_mode.hpp"

#include <catch2/catch.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../../proto/transcript.hpp"

using namespace gs::sim::game;

namespace {

// the play_modes list of the first recorded monitor message
std::vector<std::string> recorded_play_modes() {
  const auto messages = gs::test::read_transcript("monitor.txt", "S2M");
  REQUIRE_FALSE(messages.empty());
  const std::string& m = messages.front().message;
  const auto begin = m.find("(play_modes ");
  REQUIRE(begin != std::string::npos);
  const auto end = m.find(')', begin);
  std::istringstream in(m.substr(begin + 12, end - begin - 12));
  std::vector<std::string> names;
  for (std::string name; in >> name;) names.push_back(name);
  return names;
}

PlayMode mode(std::size_t i) { return static_cast<PlayMode>(i); }

}  // namespace

TEST_CASE("the play modes are the real server's, in its order", "[unit][game]") {
  const auto recorded = recorded_play_modes();
  REQUIRE(recorded.size() == kPlayModes);
  for (std::size_t i = 0; i < kPlayModes; ++i) {
    INFO("play mode " << i);
    CHECK(play_mode_name(mode(i)) == recorded[i]);
    CHECK(play_mode_names()[i] == recorded[i]);
    CHECK(play_mode_from_name(recorded[i]) == mode(i));
  }
  CHECK(play_mode_name(PlayMode::before_kick_off) == "BeforeKickOff");
  CHECK(play_mode_name(PlayMode::play_on) == "PlayOn");
  CHECK(play_mode_name(PlayMode::game_over) == "GameOver");
}

TEST_CASE("a play mode is found only by its exact name", "[unit][game]") {
  CHECK_FALSE(play_mode_from_name("Nope").has_value());
  CHECK_FALSE(play_mode_from_name("").has_value());
  CHECK_FALSE(play_mode_from_name("playon").has_value());
  CHECK_FALSE(play_mode_from_name("Play On").has_value());
  CHECK_FALSE(play_mode_from_name("PlayOn ").has_value());
}

TEST_CASE("a beam acts before kick-off and after a goal only", "[unit][game]") {
  std::vector<std::string> allowed;
  for (std::size_t i = 0; i < kPlayModes; ++i)
    if (beam_allowed(mode(i))) allowed.emplace_back(play_mode_name(mode(i)));
  CHECK(allowed == std::vector<std::string>{"BeforeKickOff", "Goal_Left", "Goal_Right"});
}

TEST_CASE("the game clock runs in every play mode but BeforeKickOff and GameOver", "[unit][game]") {
  for (std::size_t i = 0; i < kPlayModes; ++i) {
    INFO(play_mode_name(mode(i)));
    const bool stopped = mode(i) == PlayMode::before_kick_off || mode(i) == PlayMode::game_over;
    CHECK(clock_runs(mode(i)) == !stopped);
    GameState s;
    s.play_mode = mode(i);
    s.game_time = 1.5;
    for (int c = 0; c < 10; ++c) advance_clock(s, 0.02);
    CHECK(s.game_time == Approx(stopped ? 1.5 : 1.7));
  }
  // a fresh game: BeforeKickOff, time 0, no goals (the real server's first GS)
  GameState fresh;
  CHECK(fresh.play_mode == PlayMode::before_kick_off);
  CHECK(fresh.game_time == 0.0);
  CHECK(fresh.score_left == 0);
  CHECK(fresh.score_right == 0);
  advance_clock(fresh, 0.02);
  CHECK(fresh.game_time == 0.0);
}

TEST_CASE("a team's kick-off is its KickOff mode", "[unit][game]") {
  CHECK(play_mode_name(kick_off(gs::sim::physics::Team::left)) == "KickOff_Left");
  CHECK(play_mode_name(kick_off(gs::sim::physics::Team::right)) == "KickOff_Right");
}
