// The trainer's commands against what rcssserver3d's TrainerCommandParser does with them
// (0.7.3 plugin/soccer/trainercommandparser/trainercommandparser.cpp; PROTOCOL.md, "Monitor ->
// server"): playMode sets the mode by its name, kickOff the team's KickOff mode, time the game
// time, score both scores; agent move and pos place a robot, ball pos and vel the ball.
#include "sim_server/game/trainer.hpp"

#include <catch2/catch.hpp>
#include <numbers>

#include "sim_server/physics/sim_model.hpp"

using namespace gs::sim::physics;
namespace game = gs::sim::game;
using namespace gs::proto;
using game::apply_trainer;

using game::PlayMode;

namespace {
struct Fixture {
  SimModel model = make_sim_model();
  World world{model};
  game::Teams teams;
  game::GameState state;
  RobotId robot = world.add_robot(0, Team::left, 0);
  Fixture() { REQUIRE(teams.join(robot, "Alpha", 7)); }
  std::optional<std::string> apply(const TrainerCommand& c) { return apply_trainer(c, teams, state, world); }
};
}  // namespace

TEST_CASE("playMode, kickOff, time and score set the game state", "[unit][game]") {
  Fixture f;
  CHECK_FALSE(f.apply(PlayModeCommand{"PlayOn"}));
  CHECK(f.state.play_mode == PlayMode::play_on);
  CHECK_FALSE(f.apply(PlayModeCommand{"Goal_Left"}));
  CHECK(f.state.play_mode == PlayMode::goal_left);
  CHECK_FALSE(f.apply(KickOffCommand{Side::right}));
  CHECK(f.state.play_mode == PlayMode::kick_off_right);
  CHECK_FALSE(f.apply(KickOffCommand{Side::left}));
  CHECK(f.state.play_mode == PlayMode::kick_off_left);
  CHECK_FALSE(f.apply(SetTimeCommand{123.5}));
  CHECK(f.state.game_time == 123.5);
  CHECK_FALSE(f.apply(ScoreCommand{2, 3}));
  CHECK(f.state.score_left == 2);
  CHECK(f.state.score_right == 3);
  // an unknown play mode changes nothing and says so
  const auto warning = f.apply(PlayModeCommand{"Play_On"});
  REQUIRE(warning);
  CHECK(*warning == "unknown play mode 'Play_On'");
  CHECK(f.state.play_mode == PlayMode::kick_off_left);
}

TEST_CASE("dropBall stops the ball and plays on", "[unit][game]") {
  Fixture f;
  f.world.set_ball_position({1.0, 2.0, f.model.ball.radius});
  f.world.set_ball_velocity({1.0, 0.0, 0.0});
  CHECK_FALSE(f.apply(DropBallCommand{}));
  CHECK(f.state.play_mode == PlayMode::play_on);
  CHECK(f.world.ball_state().vel.norm() == 0.0);
  CHECK(f.world.ball_state().pos.x() == Approx(1.0));
}

TEST_CASE("agent and ball commands place a robot by team and number, and the ball", "[unit][game]") {
  Fixture f;
  // move: ROT 0 faces +y, -90 degrees +x (PROTOCOL.md)
  AgentCommand move{7, Side::left, AgentMove{{2.0, 3.0, 0.6}, -std::numbers::pi / 2.0}, std::nullopt, std::nullopt};
  CHECK_FALSE(f.apply(move));
  const BodyState torso = f.world.body_state(f.robot, 0);
  CHECK(torso.pos.isApprox(Eigen::Vector3d(2.0, 3.0, 0.6)));
  CHECK((torso.rot * Eigen::Vector3d::UnitY()).x() == Approx(1.0));
  // pos: the position only
  AgentCommand pos{7, Side::left, std::nullopt, Vec3{-1.0, -1.0, 0.7}, std::nullopt};
  CHECK_FALSE(f.apply(pos));
  CHECK(f.world.body_state(f.robot, 0).pos.isApprox(Eigen::Vector3d(-1.0, -1.0, 0.7)));
  // ours, reset: standing at (X, Y), ROT in the monitor's convention (0 faces +y)
  AgentCommand reset{7, Side::left, std::nullopt, std::nullopt, AgentReset{1.0, 1.0, 0.0}};
  CHECK_FALSE(f.apply(reset));
  CHECK(f.world.body_state(f.robot, 0).pos.x() == Approx(1.0));
  CHECK((f.world.body_state(f.robot, 0).rot * Eigen::Vector3d::UnitY()).y() == Approx(1.0));
  // no such robot: nothing moves
  AgentCommand nobody{7, Side::right, AgentMove{{5.0, 5.0, 0.6}, 0.0}, std::nullopt, std::nullopt};
  const auto warning = f.apply(nobody);
  REQUIRE(warning);
  CHECK(*warning == "no robot number 7 on the Right team");
  CHECK(f.world.body_state(f.robot, 0).pos.x() == Approx(1.0));
  // the ball
  CHECK_FALSE(f.apply(BallCommand{Vec3{3.0, -2.0, 0.5}, std::nullopt}));
  CHECK(f.world.ball_state().pos.isApprox(Eigen::Vector3d(3.0, -2.0, 0.5)));
  CHECK_FALSE(f.apply(BallCommand{std::nullopt, Vec3{0.0, 1.0, 0.0}}));
  CHECK(f.world.ball_state().vel.isApprox(Eigen::Vector3d(0.0, 1.0, 0.0)));
}

TEST_CASE("the session's commands change nothing in the game", "[unit][game]") {
  Fixture f;
  f.state.play_mode = PlayMode::play_on;
  CHECK_FALSE(f.apply(KillSimCommand{}));
  CHECK_FALSE(f.apply(ReqFullStateCommand{}));
  CHECK(f.state.play_mode == PlayMode::play_on);
  CHECK(f.state.game_time == 0.0);
}
