// Teams and numbers against the real server's GameStateAspect (rcssserver3d 0.7.3
// plugin/soccer/gamestateaspect/gamestateaspect.cpp): GetTeamIndex gives the first team name the
// left side, the second the right and refuses a third, and keeps a name's side for the rest of
// the game; RequestUniformNumber gives number 0 the lowest free one
// from 1; InsertUnum refuses a number taken in the same team.
#include "sim_server/game/teams.hpp"

#include <catch2/catch.hpp>

using namespace gs::sim::physics;
namespace game = gs::sim::game;
using game::Identity;
using game::Teams;

TEST_CASE("the first team name plays left, the second right, a third is refused", "[unit][game]") {
  Teams t;
  CHECK(t.names() == std::array<std::string, 2>{"", ""});
  CHECK(t.join(1, "Alpha", 1) == Identity{1, Team::left});
  CHECK(t.join(2, "Beta", 1) == Identity{1, Team::right});
  CHECK(t.join(3, "Alpha", 2) == Identity{2, Team::left});
  CHECK_FALSE(t.join(4, "Gamma", 1).has_value());
  CHECK(t.names() == std::array<std::string, 2>{"Alpha", "Beta"});
  CHECK_FALSE(t.identity(4).has_value());
  CHECK(t.name_of(2) == "Beta");
  CHECK(t.name_of(3) == "Alpha");
}

TEST_CASE("number 0 takes the lowest free number, a taken number is refused in its team only", "[unit][game]") {
  Teams t;
  CHECK(t.join(1, "Alpha", 0) == Identity{1, Team::left});
  CHECK(t.join(2, "Alpha", 3) == Identity{3, Team::left});
  CHECK(t.join(3, "Alpha", 0) == Identity{2, Team::left});
  CHECK(t.join(4, "Alpha", 0) == Identity{4, Team::left});
  CHECK_FALSE(t.join(5, "Alpha", 3).has_value());
  CHECK(t.join(6, "Beta", 3) == Identity{3, Team::right});  // the other team's 3
  CHECK(t.join(7, "Beta", 0) == Identity{1, Team::right});
  CHECK(t.find(Team::left, 3) == RobotId{2});
  CHECK(t.find(Team::right, 3) == RobotId{6});
  CHECK_FALSE(t.find(Team::right, 2).has_value());
}

TEST_CASE("a number is free again when its player leaves, and a team keeps its side", "[unit][game]") {
  Teams t;
  REQUIRE(t.join(1, "Alpha", 1));
  REQUIRE(t.join(2, "Beta", 1));
  t.leave(1);
  t.leave(1);  // twice is nothing
  CHECK_FALSE(t.identity(1).has_value());
  CHECK_FALSE(t.find(Team::left, 1).has_value());
  // the side still belongs to Alpha: a third name is still refused
  CHECK_FALSE(t.join(3, "Gamma", 1).has_value());
  CHECK(t.join(3, "Alpha", 1) == Identity{1, Team::left});
}

TEST_CASE("before its init a robot has no identity and speaks for the left team's name", "[unit][game]") {
  Teams t;
  CHECK_FALSE(t.identity(9).has_value());
  CHECK(t.name_of(9).empty());
  REQUIRE(t.join(1, "Alpha", 1));
  REQUIRE(t.join(2, "Beta", 1));
  CHECK(t.name_of(9) == "Alpha");
}
