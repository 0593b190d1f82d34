// The game around the physics: teams, the game state and its clock, beams' rule, the ball held
// before kick-off, say and hear, the trainer's commands. The session layer calls it with what
// agents and trainers sent; it knows no sockets.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proto/agent_messages.hpp"
#include "proto/monitor_messages.hpp"
#include "sim_server/game/play_mode.hpp"
#include "sim_server/game/say.hpp"
#include "sim_server/game/teams.hpp"
#include "sim_server/physics/world.hpp"

namespace gs::sim::game {

/// One game on one physics::World. A cycle: the session layer applies the commands due, calls
/// before_step(), steps the physics::World, calls after_step() and then reads hears() and state().
class Game {
 public:
  /// `model` (the field's ball and the cycle's step) must outlive the Game.
  explicit Game(const physics::SimModel& model) : model_(model) {}

  /// The game state (play mode, game time, scores).
  [[nodiscard]] const GameState& state() const { return state_; }
  /// The teams and their players.
  [[nodiscard]] const Teams& teams() const { return teams_; }

  /// An agent's init for `robot` (see Teams::join): on success the robot gets its team and
  /// number in `world` and is put at its team's init position by the next step (physics::World::init).
  /// Returns its identity, or std::nullopt (nothing changed) when it cannot join.
  [[nodiscard]] std::optional<Identity> init(physics::World& world, physics::RobotId robot, std::string_view team_name, int unum);
  /// The robot left the game (its agent went): its number is free again.
  void leave(physics::RobotId robot);
  /// `speaker` says `message` in this cycle, for its team (see Radio).
  void say(physics::RobotId speaker, std::string message);
  /// A trainer command (see apply_trainer); returns a warning to log, or std::nullopt.
  [[nodiscard]] std::optional<std::string> trainer(physics::World& world, const proto::TrainerCommand& command);

  /// The rules before a step: in BeforeKickOff, while `robots` (any robot is in the game), the
  /// ball is put back on the centre spot at rest; beams act in the step only in the play modes
  /// that allow them (beam_allowed); the game clock advances by one step (advance_clock).
  void before_step(physics::World& world, bool robots);
  /// After a step: what was said reaches the listeners (Radio::next_cycle).
  void after_step() { radio_.next_cycle(); }
  /// Appends what `listener` hears after this step (Radio::hears, at the game time).
  void hears(const physics::World& world, physics::RobotId listener, std::vector<proto::Hear>& out) const {
    radio_.hears(world, listener, state_.game_time, out);
  }

 private:
  const physics::SimModel& model_;
  GameState state_;
  Teams teams_;
  Radio radio_;
};

}  // namespace gs::sim::game
