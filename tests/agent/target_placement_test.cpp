// The seeded placement of a walk-to-targets evaluation's points (no server): each walk turns and
// scales its whole course about the start by its own draw, the same walk index draws the same, and
// the run config's "placement" is read with its bad values named.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "agent/runtime/walk_objective.hpp"

namespace {

using gs::agent::runtime::placed_target;
using gs::agent::runtime::TargetPlacement;
using gs::agent::runtime::TargetPoint;
using gs::agent::runtime::walk_objective_config;

constexpr double deg = std::numbers::pi / 180.0;

TargetPoint curve() { return TargetPoint{4.0, 45.0 * deg, {{2.0, 10.0 * deg}, {3.0, 30.0 * deg}}}; }

}  // namespace

TEST_CASE("without a placement a target is walked where it is", "[agent][objective]") {
  const TargetPoint p = placed_target(curve(), TargetPlacement{}, 3);
  CHECK(p.distance == 4.0);
  CHECK(p.bearing == 45.0 * deg);
  REQUIRE(p.via.size() == 2);
  CHECK(p.via[1].first == 3.0);
}

TEST_CASE("a placement turns and scales the whole course within its bounds, the same for the same walk",
          "[agent][objective]") {
  const TargetPlacement placement{7, 0.5, 10.0 * deg};
  double lowest = 1.0, highest = -1.0, shortest = 9.0, longest = 0.0;
  for (std::uint64_t w = 0; w < 200; ++w) {
    const TargetPoint p = placed_target(curve(), placement, w);
    const double turn = p.bearing - 45.0 * deg, scale = p.distance / 4.0;
    CHECK(std::abs(turn) <= 10.0 * deg);
    CHECK(std::abs(p.distance - 4.0) <= 0.5);
    // the course keeps its shape: each via point turned by the same angle, scaled by the same factor
    REQUIRE(p.via.size() == 2);
    CHECK(p.via[0].first == Approx(2.0 * scale));
    CHECK(p.via[1].first == Approx(3.0 * scale));
    CHECK(p.via[0].second == Approx(10.0 * deg + turn));
    CHECK(p.via[1].second == Approx(30.0 * deg + turn));
    // the same walk index draws the same placement
    const TargetPoint again = placed_target(curve(), placement, w);
    CHECK(again.distance == p.distance);
    CHECK(again.bearing == p.bearing);
    lowest = std::min(lowest, turn);
    highest = std::max(highest, turn);
    shortest = std::min(shortest, p.distance);
    longest = std::max(longest, p.distance);
  }
  // uniform draws over 200 walks reach the outer fifth of each range on both sides
  CHECK(lowest < -8.0 * deg);
  CHECK(highest > 8.0 * deg);
  CHECK(shortest < 3.6);
  CHECK(longest > 4.4);
  // another seed, other placements
  const TargetPoint a = placed_target(curve(), placement, 0);
  const TargetPoint b = placed_target(curve(), TargetPlacement{8, 0.5, 10.0 * deg}, 0);
  CHECK(a.bearing != b.bearing);
}

TEST_CASE("the run config's placement is read and its bad values are named", "[agent][objective]") {
  nlohmann::json oc = {{"gait", "default"},
                       {"trial", {{"targets", {{{"distance", 3.0}, {"bearing_deg", 30.0}}}},
                                  {"placement", {{"seed", 5}, {"distance", 0.4}, {"bearing_deg", 12.0}}}}}};
  const auto config = walk_objective_config({"Ds"}, oc);
  CHECK(config.placement.seed == 5);
  CHECK(config.placement.distance == 0.4);
  CHECK(config.placement.bearing == Approx(12.0 * deg));
  auto refused = [&](auto edit, const char* named) {
    nlohmann::json bad = oc;
    edit(bad["trial"]);
    CHECK_THROWS_WITH(walk_objective_config({"Ds"}, bad), Catch::Contains(named));
  };
  refused([](nlohmann::json& t) { t["placement"]["angle"] = 3; }, "placement.angle");
  refused([](nlohmann::json& t) { t["placement"]["distance"] = 3.0; }, "below every target's distance");
  refused([](nlohmann::json& t) { t["placement"]["bearing_deg"] = -1; }, "placement.bearing_deg");
  refused([](nlohmann::json& t) { t["placement"]["seed"] = 1.5; }, "placement.seed");
  refused([](nlohmann::json& t) { t.erase("targets"); }, "placement needs targets");
}
