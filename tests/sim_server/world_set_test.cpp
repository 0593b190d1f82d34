#include "sim_server/physics/world_set.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

using namespace gs::sim::physics;

namespace {
// torso states of every world after 200 cycles of a different joint drive per world
std::vector<double> run(int threads) {
  const auto model = make_sim_model();
  WorldSet set(model, 5, WorldOptions{}, threads);
  std::vector<RobotId> ids;
  for (int i = 0; i < set.size(); ++i) {
    ids.push_back(set.world(i).add_robot(i % 5, Team::left, 1));
    set.world(i).reset_robot(ids.back(), -4.0, 0.0, 0.0);
  }
  for (int c = 0; c < 200; ++c) {
    for (int i = 0; i < set.size(); ++i) {
      set.world(i).set_effector(ids[static_cast<std::size_t>(i)], "lae1", std::sin(0.1 * c * (i + 1)));
      set.world(i).set_effector(ids[static_cast<std::size_t>(i)], "rle3", 0.5 * std::sin(0.07 * c * (i + 1)));
    }
    set.step_all();
  }
  std::vector<double> s;
  for (int i = 0; i < set.size(); ++i) {
    const BodyState b = set.world(i).body_state(ids[static_cast<std::size_t>(i)], 0);
    s.insert(s.end(), b.pos.data(), b.pos.data() + 3);
    s.insert(s.end(), b.vel.data(), b.vel.data() + 3);
    CHECK(set.world(i).time() == Approx(4.0));
  }
  return s;
}
}  // namespace

TEST_CASE("worlds stepped on two threads give the states of one thread, bit for bit", "[unit][world_set]") {
  const std::vector<double> one = run(1);
  const std::vector<double> two = run(2);
  REQUIRE(one.size() == two.size());
  CHECK(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)) == 0);
  CHECK(one[0] != one[6]);  // the worlds really differ from each other
}

TEST_CASE("a world set rejects bad counts naming them", "[unit][world_set]") {
  const auto model = make_sim_model();
  CHECK_THROWS_WITH(WorldSet(model, 0, WorldOptions{}, 1), Catch::Contains("worlds"));
  CHECK_THROWS_WITH(WorldSet(model, 2, WorldOptions{}, 0), Catch::Contains("threads"));
  WorldOptions o;
  o.threads = 2;
  CHECK_THROWS_WITH(WorldSet(model, 2, o, 2), Catch::Contains("options.threads"));
  WorldSet set(model, 2, WorldOptions{}, 2);
  CHECK_THROWS_AS(set.world(2), std::out_of_range);
}
