// The game's rules around a step: the ball held on the centre spot in BeforeKickOff while robots
// play (rcssserver3d's SoccerRuleAspect::UpdateBeforeKickOff), beams acting only in the modes
// that allow them (BeamEffector), the game clock (GameStateAspect::Update), an init placing the
// robot at its team's init position and say reaching the others with the team's name.
#include "sim_server/game/game.hpp"

#include <catch2/catch.hpp>

#include "sim_server/physics/sim_model.hpp"

using namespace gs::sim::physics;
namespace game = gs::sim::game;
using game::Game;
using game::PlayMode;
using gs::proto::PlayModeCommand;

namespace {
void cycle(Game& g, World& w, bool robots = true) {
  g.before_step(w, robots);
  w.step();
  g.after_step();
}
}  // namespace

TEST_CASE("before kick-off the ball stays on the centre spot while robots play", "[unit][game]") {
  const SimModel model = make_sim_model();
  World w(model);
  Game g(model);
  w.set_ball_position({3.0, 1.0, model.ball.radius});
  // no robot: the ball stays where it was put
  cycle(g, w, false);
  CHECK(w.ball_state().pos.x() == Approx(3.0).margin(1e-6));
  // a robot: back on the centre spot, at rest
  w.set_ball_velocity({1.0, 0.0, 0.0});
  cycle(g, w, true);
  CHECK(w.ball_state().pos.head<2>().norm() == Approx(0.0).margin(1e-9));
  CHECK(w.ball_state().pos.z() == Approx(model.ball.radius).margin(1e-3));
  // in PlayOn it rolls
  REQUIRE_FALSE(g.trainer(w, PlayModeCommand{"PlayOn"}));
  w.set_ball_position({3.0, 1.0, model.ball.radius});
  w.set_ball_velocity({1.0, 0.0, 0.0});
  cycle(g, w, true);
  CHECK(w.ball_state().pos.x() > 3.0);
}

TEST_CASE("the game clock runs with the steps once the game is on", "[unit][game]") {
  const SimModel model = make_sim_model();
  World w(model);
  Game g(model);
  for (int i = 0; i < 5; ++i) cycle(g, w);
  CHECK(g.state().game_time == 0.0);
  REQUIRE_FALSE(g.trainer(w, PlayModeCommand{"PlayOn"}));
  for (int i = 0; i < 10; ++i) cycle(g, w);
  CHECK(g.state().game_time == Approx(10 * model.world.step));
  REQUIRE_FALSE(g.trainer(w, PlayModeCommand{"GameOver"}));
  for (int i = 0; i < 10; ++i) cycle(g, w);
  CHECK(g.state().game_time == Approx(10 * model.world.step));
}

TEST_CASE("a beam acts in BeforeKickOff and after a goal, not in PlayOn", "[unit][game]") {
  const SimModel model = make_sim_model();
  World w(model);
  Game g(model);
  const RobotId r = w.add_robot(0, Team::left, 0);
  REQUIRE(g.init(w, r, "Alpha", 1));
  auto beam_to = [&](double x) {
    w.beam(r, x, 0.0, 0.0);
    for (int i = 0; i < 3; ++i) cycle(g, w);  // realized a cycle after it was given
    return w.body_state(r, 0).pos.x();
  };
  CHECK(beam_to(-5.0) == Approx(-5.0).margin(0.05));
  REQUIRE_FALSE(g.trainer(w, PlayModeCommand{"PlayOn"}));
  CHECK(beam_to(-8.0) == Approx(-5.0).margin(0.05));
  REQUIRE_FALSE(g.trainer(w, PlayModeCommand{"Goal_Right"}));
  CHECK(beam_to(-8.0) == Approx(-8.0).margin(0.05));
}

TEST_CASE("an init gives the robot its number and team in the world, and leaving frees the number", "[unit][game]") {
  const SimModel model = make_sim_model();
  World w(model);
  Game g(model);
  const RobotId a = w.add_robot(0, Team::left, 0);
  const RobotId b = w.add_robot(0, Team::left, 0);
  const auto who = g.init(w, a, "Alpha", 0);
  REQUIRE(who);
  CHECK(who->unum == 1);
  CHECK(w.robot_unum(a) == 1);
  CHECK(g.init(w, b, "Beta", 0));
  CHECK(w.robot_team(b) == Team::right);
  CHECK(g.teams().names() == std::array<std::string, 2>{"Alpha", "Beta"});
  // the init is realized like an effector, in the second step (WorldParams::action_delay_cycles):
  // the robot at its team's init position by its own goal
  cycle(g, w);
  CHECK_FALSE(w.perception(a).initialized);
  cycle(g, w);
  CHECK(w.perception(a).initialized);
  CHECK(w.body_state(a, 0).pos.x() < -13.0);
  CHECK(w.body_state(b, 0).pos.x() > 13.0);
  g.leave(a);
  CHECK_FALSE(g.teams().find(Team::left, 1).has_value());
}

TEST_CASE("what a robot says is heard with its team's name two cycles later", "[unit][game]") {
  const SimModel model = make_sim_model();
  World w(model);
  Game g(model);
  const RobotId a = w.add_robot(0, Team::left, 0);
  const RobotId b = w.add_robot(0, Team::left, 0);
  REQUIRE(g.init(w, a, "Alpha", 0));
  REQUIRE(g.init(w, b, "Beta", 0));
  g.say(b, "hello");
  std::vector<gs::proto::Hear> heard;
  cycle(g, w);
  g.hears(w, a, heard);
  CHECK(heard.empty());
  cycle(g, w);
  g.hears(w, a, heard);
  REQUIRE(heard.size() == 1);
  CHECK(heard[0].team == "Beta");
  CHECK(heard[0].message == "hello");
  CHECK_FALSE(heard[0].self);
}
