// The rcssserver3d play modes and the game state the GS perceptor and the monitor carry, with
// the rules that hang on the mode alone: when the game clock runs and when a beam acts. As the
// real server's GameStateAspect (Update, KickOff) and BeamEffector (PrePhysicsUpdateInternal).
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "sim_server/physics/sensors.hpp"

namespace gs::sim::game {

/// The rcssserver3d play modes, in the order of the monitor's play_modes list (the monitor's
/// `play_mode` is this index).
enum class PlayMode {
  before_kick_off, kick_off_left, kick_off_right, play_on, kick_in_left, kick_in_right,
  corner_kick_left, corner_kick_right, goal_kick_left, goal_kick_right, offside_left,
  offside_right, game_over, goal_left, goal_right, free_kick_left, free_kick_right,
  direct_free_kick_left, direct_free_kick_right, pass_left, pass_right
};

/// How many play modes there are.
inline constexpr std::size_t kPlayModes = 21;

/// The server's names of all play modes ("BeforeKickOff", "KickOff_Left", ...), in PlayMode order.
[[nodiscard]] const std::array<std::string_view, kPlayModes>& play_mode_names();

/// The server's name of a play mode ("BeforeKickOff", "PlayOn", ...).
[[nodiscard]] std::string_view play_mode_name(PlayMode mode);

/// The play mode called `name` (spelt exactly as the server spells it); std::nullopt when there is none.
[[nodiscard]] std::optional<PlayMode> play_mode_from_name(std::string_view name);

/// Whether an agent's beam acts in `mode`: only in BeforeKickOff, Goal_Left and Goal_Right.
[[nodiscard]] bool beam_allowed(PlayMode mode);

/// Whether the game clock runs in `mode`: in every mode except BeforeKickOff and GameOver.
[[nodiscard]] bool clock_runs(PlayMode mode);

/// The kick-off of a team: KickOff_Left or KickOff_Right.
[[nodiscard]] PlayMode kick_off(physics::Team team);

/// The game state: changed by agents' and trainers' commands and by the clock, read by the GS
/// perceptor and the monitor header.
struct GameState {
  PlayMode play_mode = PlayMode::before_kick_off;
  double game_time = 0.0;  ///< s
  int score_left = 0;
  int score_right = 0;
};

/// One cycle of the game clock: adds `step` (s) to the game time when the clock runs in the
/// current play mode.
void advance_clock(GameState& state, double step);

}  // namespace gs::sim::game
