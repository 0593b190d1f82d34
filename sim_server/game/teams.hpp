// Teams and uniform numbers: which side an agent's init puts it on and which number it gets,
// as the real server's GameStateAspect (GetTeamIndex, RequestUniform) decides them.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "sim_server/physics/world.hpp"

namespace gs::sim::game {

/// Who a robot is: its uniform number and side.
struct Identity {
  int unum = 0;
  physics::Team team = physics::Team::left;
  bool operator==(const Identity&) const = default;
};

/// The two teams' names and their players. The first team name an init gives plays left, the
/// second right; a third is refused. Numbers are unique within a team; number 0 asks for the
/// lowest free one from 1.
/// NOTE: the real server allows 11 players a team; here a team may have more (robots train
/// side by side in one world).
class Teams {
 public:
  /// An agent's init for `robot`: its side by `team_name`, its number `unum` (0: the lowest
  /// free one). Returns std::nullopt, and places nobody, when both sides belong to other team
  /// names or the number is taken. A name keeps its side once it has one, even when the number
  /// was refused or its players left (as on the real server). A robot that has joined must
  /// leave before it joins again.
  [[nodiscard]] std::optional<Identity> join(physics::RobotId robot, std::string_view team_name, int unum);
  /// Removes `robot` from its team (nothing when it is in none); its number is free again.
  void leave(physics::RobotId robot);
  /// The identity of `robot`; std::nullopt before its init.
  [[nodiscard]] std::optional<Identity> identity(physics::RobotId robot) const;
  /// The robot playing number `unum` on `team`; std::nullopt when there is none.
  [[nodiscard]] std::optional<physics::RobotId> find(physics::Team team, int unum) const;
  /// The left and right teams' names; empty while no init has claimed the side.
  [[nodiscard]] const std::array<std::string, 2>& names() const { return names_; }
  /// The name of the team `robot` plays for; the left team's name (maybe empty) before its init.
  [[nodiscard]] const std::string& name_of(physics::RobotId robot) const;

 private:
  std::array<std::string, 2> names_;
  std::map<physics::RobotId, Identity> members_;
};

}  // namespace gs::sim::game
