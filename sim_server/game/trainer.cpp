#include "sim_server/game/trainer.hpp"

#include <numbers>

namespace gs::sim::game {

std::optional<std::string> apply_trainer(const proto::TrainerCommand& command, const Teams& teams, GameState& state,
                                         physics::World& world) {
  auto vec = [](const proto::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); };
  // a robot: placed at once
  if (const auto* agent = std::get_if<proto::AgentCommand>(&command)) {
    const physics::Team team = agent->team == proto::Side::left ? physics::Team::left : physics::Team::right;
    const auto robot = teams.find(team, agent->unum);
    if (!robot)
      return "no robot number " + std::to_string(agent->unum) + " on the " +
             (agent->team == proto::Side::left ? "Left" : "Right") + " team";
    if (agent->reset)
      world.reset_robot(*robot, agent->reset->x, agent->reset->y, agent->reset->yaw + std::numbers::pi / 2);
    if (agent->move) world.move_robot(*robot, vec(agent->move->pos), agent->move->yaw);
    if (agent->pos) world.set_robot_position(*robot, vec(*agent->pos));
    return std::nullopt;
  }
  // the ball
  if (const auto* ball = std::get_if<proto::BallCommand>(&command)) {
    if (ball->pos) world.set_ball_position(vec(*ball->pos));
    if (ball->vel) world.set_ball_velocity(vec(*ball->vel));
    return std::nullopt;
  }
  // the game state
  if (const auto* mode = std::get_if<proto::PlayModeCommand>(&command)) {
    const auto m = play_mode_from_name(mode->mode);
    if (!m) return "unknown play mode '" + mode->mode + "'";
    state.play_mode = *m;
  } else if (const auto* kick = std::get_if<proto::KickOffCommand>(&command)) {
    state.play_mode = kick_off(kick->team == proto::Side::left ? physics::Team::left : physics::Team::right);
  } else if (std::holds_alternative<proto::DropBallCommand>(command)) {
    world.set_ball_velocity(Eigen::Vector3d::Zero());
    state.play_mode = PlayMode::play_on;
  } else if (const auto* time = std::get_if<proto::SetTimeCommand>(&command)) {
    state.game_time = time->time;
  } else if (const auto* score = std::get_if<proto::ScoreCommand>(&command)) {
    state.score_left = score->left;
    state.score_right = score->right;
  }
  return std::nullopt;
}

}  // namespace gs::sim::game
