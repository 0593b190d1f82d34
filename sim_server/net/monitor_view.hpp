// What the simulator shows on its monitor port: the environment header and a scene graph of
// the field, the ball and every robot's bodies, in rcssserver3d's monitor format (see
// proto/monitor_messages.hpp). Tools that read positions take each body's world transform
// from its TRF node; a robot's torso is the mesh models/naobody<T>.obj, the ball models/soccerball.obj.
#pragma once

#include <array>
#include <string>

#include "proto/monitor_messages.hpp"
#include "sim_server/game/play_mode.hpp"
#include "sim_server/physics/world.hpp"

namespace gs::sim::net {

/// The full state: every header field and the whole scene graph (RSG). `game` gives the
/// header's time, play mode and scores; `team_names` are the left and right teams' names
/// (empty when nobody has joined).
[[nodiscard]] proto::MonitorMessage monitor_full_state(const physics::World& world, const physics::SimModel& model,
                                                       const game::GameState& game,
                                                       const std::array<std::string, 2>& team_names);

/// An update: the time, play mode and scores in the header and every transform of the same
/// graph shape (RDS), which a monitor applies to the last full state it got.
[[nodiscard]] proto::MonitorMessage monitor_update(const physics::World& world, const physics::SimModel& model,
                                                   const game::GameState& game,
                                                   const std::array<std::string, 2>& team_names);

}  // namespace gs::sim::net
