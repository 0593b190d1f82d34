#include "sim_server/game/teams.hpp"

namespace gs::sim::game {

std::optional<Identity> Teams::join(physics::RobotId robot, std::string_view team_name, int unum) {
  // the first team name plays left, the second right
  int side = -1;
  for (int s = 0; s < 2; ++s)
    if (names_[static_cast<std::size_t>(s)] == team_name) side = s;
  for (int s = 0; s < 2 && side < 0; ++s)
    if (names_[static_cast<std::size_t>(s)].empty()) {
      names_[static_cast<std::size_t>(s)] = std::string(team_name);
      side = s;
    }
  if (side < 0) return std::nullopt;
  const physics::Team team = side == 0 ? physics::Team::left : physics::Team::right;

  // a number is unique in its team; 0 takes the lowest free one
  auto taken = [&](int n) {
    for (const auto& [id, who] : members_)
      if (id != robot && who.team == team && who.unum == n) return true;
    return false;
  };
  if (unum == 0) {
    unum = 1;
    while (taken(unum)) ++unum;
  } else if (taken(unum)) {
    return std::nullopt;
  }
  const Identity who{unum, team};
  members_[robot] = who;
  return who;
}

void Teams::leave(physics::RobotId robot) { members_.erase(robot); }

std::optional<Identity> Teams::identity(physics::RobotId robot) const {
  const auto it = members_.find(robot);
  if (it == members_.end()) return std::nullopt;
  return it->second;
}

std::optional<physics::RobotId> Teams::find(physics::Team team, int unum) const {
  for (const auto& [id, who] : members_)
    if (who.team == team && who.unum == unum) return id;
  return std::nullopt;
}

const std::string& Teams::name_of(physics::RobotId robot) const {
  const auto who = identity(robot);
  return names_[who && who->team == physics::Team::right ? 1 : 0];
}

}  // namespace gs::sim::game
