// Conversion between the physics' structs and the agent protocol's typed messages: the
// session layer's only job besides moving bytes. Units stay SI on both sides (proto converts
// to the wire's degrees when it formats).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "proto/agent_messages.hpp"
#include "sim_server/game/play_mode.hpp"
#include "sim_server/game/teams.hpp"
#include "sim_server/physics/sensors.hpp"
#include "sim_server/physics/world.hpp"

namespace gs::sim::net {

/// Who a robot is, for the GS perceptor's first message after init.
using Identity = game::Identity;

/// Memory of a See kept between two cycles with one (a See comes every third cycle), so that
/// to_message into a reused Perception allocates nothing once the sizes have settled.
struct PerceptionSpare {
  std::optional<proto::Vision> vision;
};

/// The perception of one robot as the agent protocol carries it: time, GS (the game state
/// `game`, with unum and team when `announce` is set), GYR, ACC, every hinge by perceptor name in the model's order (the
/// real server's), FRP of the feet in contact and See when the physics produced one; no hears
/// (the caller adds them). `type` names the joints; `team_names` gives the names of the left
/// and right teams, which See uses for other players (as the real server does).
[[nodiscard]] proto::Perception to_message(const physics::Perception& p, const game::GameState& game,
                                        const model::RobotType& type,
                                        const std::optional<Identity>& announce,
                                        const std::array<std::string, 2>& team_names);

/// The same into `out`, for the per-cycle loop: every field of `out` is overwritten (hears and
/// unknown items are cleared), but its vectors and strings keep their memory. With `spare`, a
/// See's memory is also kept over the cycles without one (keep one spare per `out`). The result
/// equals the returned value of the overload above, whatever `out` held before.
void to_message(const physics::Perception& p, const game::GameState& game, const model::RobotType& type,
             const std::optional<Identity>& announce, const std::array<std::string, 2>& team_names, proto::Perception& out, PerceptionSpare* spare = nullptr);

/// The wire's side of a team.
[[nodiscard]] proto::Side to_message(physics::Team team);

}  // namespace gs::sim::net
