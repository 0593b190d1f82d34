// The trainer's commands on the monitor port that act on the game and the world, as the real
// server's TrainerCommandParser applies them: place a robot or the ball, set the play mode, the
// game time or the score.
#pragma once

#include <optional>
#include <string>

#include "proto/monitor_messages.hpp"
#include "sim_server/game/play_mode.hpp"
#include "sim_server/game/teams.hpp"
#include "sim_server/physics/world.hpp"

namespace gs::sim::game {

/// Applies one trainer command at once:
/// - `(agent (unum N) (team T) ...)`: `(move X Y Z ROT)` and `(pos X Y Z)` place the torso
///   (physics::World::move_robot, physics::World::set_robot_position); ours, `(reset X Y ROT)`, stands the robot
///   at (X, Y) facing ROT (rad, the monitor's convention: 0 faces +y);
/// - `(ball (pos ...) (vel ...))`: the ball's position (at rest) and velocity;
/// - `(playMode NAME)`: the play mode; `(kickOff T)`: KickOff_Left or KickOff_Right;
/// - `(dropBall)`: the ball stopped where it is, PlayOn;
/// - `(time T)`: the game time; `(score L R)`: the scores.
/// The session's commands (killsim, reqfullstate, unknown ones) change nothing here.
/// Returns a warning for the caller to log when the command names no robot of `teams` or an
/// unknown play mode (and then changes nothing), std::nullopt otherwise.
[[nodiscard]] std::optional<std::string> apply_trainer(const proto::TrainerCommand& command, const Teams& teams,
                                                       GameState& state, physics::World& world);

}  // namespace gs::sim::game
