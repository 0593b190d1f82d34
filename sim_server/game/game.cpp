#include "sim_server/game/game.hpp"

#include "sim_server/game/trainer.hpp"

namespace gs::sim::game {

std::optional<Identity> Game::init(physics::World& world, physics::RobotId robot, std::string_view team_name, int unum) {
  const auto who = teams_.join(robot, team_name, unum);
  if (!who) return std::nullopt;
  world.set_robot_identity(robot, who->team, who->unum);
  world.init(robot);  // placed, and announced in GS, when the world realizes it
  return who;
}

void Game::leave(physics::RobotId robot) { teams_.leave(robot); }

void Game::say(physics::RobotId speaker, std::string message) { radio_.say(speaker, teams_.name_of(speaker), std::move(message)); }

std::optional<std::string> Game::trainer(physics::World& world, const proto::TrainerCommand& command) {
  return apply_trainer(command, teams_, state_, world);
}

// NOTE: the real server's SoccerRuleAspect::UpdateBeforeKickOff, after each physics step: while
// the play mode is BeforeKickOff and an agent is connected, the ball is put back on the centre
// spot at rest (so a (playMode BeforeKickOff) from a trainer also brings the ball back, which UT
// Austin Villa's kick task relies on). Here it runs before the step, which is the same place in
// the loop of cycles.
void Game::before_step(physics::World& world, bool robots) {
  // the ball held on the centre spot before kick-off
  if (state_.play_mode == PlayMode::before_kick_off && robots)
    world.set_ball_position(Eigen::Vector3d(0.0, 0.0, model_.ball.radius));
  // BeamEffector: the beams this step realizes act only in some play modes
  world.enable_beams(beam_allowed(state_.play_mode));
  // the game clock
  advance_clock(state_, model_.world.step);
}

}  // namespace gs::sim::game
