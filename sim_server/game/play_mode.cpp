#include "sim_server/game/play_mode.hpp"

namespace gs::sim::game {
namespace {

constexpr std::array<std::string_view, kPlayModes> names = {
    "BeforeKickOff", "KickOff_Left", "KickOff_Right", "PlayOn", "KickIn_Left", "KickIn_Right",
    "corner_kick_left", "corner_kick_right", "goal_kick_left", "goal_kick_right", "offside_left",
    "offside_right", "GameOver", "Goal_Left", "Goal_Right", "free_kick_left", "free_kick_right",
    "direct_free_kick_left", "direct_free_kick_right", "pass_left", "pass_right"};

static_assert(static_cast<std::size_t>(PlayMode::pass_right) + 1 == kPlayModes);

}  // namespace

const std::array<std::string_view, kPlayModes>& play_mode_names() { return names; }

std::string_view play_mode_name(PlayMode mode) { return names.at(static_cast<std::size_t>(mode)); }

std::optional<PlayMode> play_mode_from_name(std::string_view name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<PlayMode>(i);
  return std::nullopt;
}

bool beam_allowed(PlayMode mode) {
  return mode == PlayMode::before_kick_off || mode == PlayMode::goal_left || mode == PlayMode::goal_right;
}

bool clock_runs(PlayMode mode) { return mode != PlayMode::before_kick_off && mode != PlayMode::game_over; }

PlayMode kick_off(physics::Team team) { return team == physics::Team::left ? PlayMode::kick_off_left : PlayMode::kick_off_right; }

void advance_clock(GameState& state, double step) {
  if (clock_runs(state.play_mode)) state.game_time += step;
}

}  // namespace gs::sim::game
