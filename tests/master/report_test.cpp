#include "master/report.hpp"

#include <catch2/catch.hpp>
#include <limits>

using gs::cluster::Sense;
using nlohmann::json;

TEST_CASE("a walk reports F, maximised, and a benchmark f, minimised", "[unit][master]") {
  const Sense walk = gs::cluster::sense_of("walk_forward");
  const Sense bench = gs::cluster::sense_of("rot_rastrigin");
  CHECK(walk.quantity == "F");
  CHECK(walk.maximised);
  CHECK(bench.quantity == "f");
  CHECK_FALSE(bench.maximised);
  // the core minimises -F: a core value of -1.75 is F = 1.75; f is the core value itself
  CHECK(gs::master::reported(-1.75, walk) == json(1.75));
  CHECK(gs::master::reported(-1.75, bench) == json(-1.75));
  CHECK(gs::master::reported(std::numeric_limits<double>::infinity(), walk).is_null());
  // and back again, as a resumed master reads its checkpoint
  CHECK(gs::master::core_of(json(1.75), walk) == -1.75);
  CHECK(gs::master::core_of(json(3.5), bench) == 3.5);
  CHECK(gs::master::core_of(json(nullptr), walk) == std::numeric_limits<double>::infinity());
  json record;
  gs::master::name_sense(record, walk);
  CHECK(record == json{{"quantity", "F"}, {"sense", "maximised"}});
  gs::master::name_sense(record, bench);
  CHECK(record == json{{"quantity", "f"}, {"sense", "minimised"}});
}

TEST_CASE("the log says how many positions were not evaluated and why", "[unit][master]") {
  // the new user's run: 40 rounds of 8 particles, 23 positions outside the search range
  CHECK(gs::master::evaluations_text(297, 23) ==
        "297 evaluations of 320 positions (23 out of the search range, not evaluated, as in CLPSO)");
  CHECK(gs::master::evaluations_text(320, 0) == "320 evaluations");
}

TEST_CASE("the first report has no improvement to speak of", "[unit][master]") {
  const double none = std::numeric_limits<double>::infinity();
  CHECK(gs::master::change_text(none, -1.75) == "first report");
  CHECK(gs::master::change_text(-1.75, -2.0) == "improved by 0.25");
  CHECK(gs::master::change_text(-1.75, -1.75) == "no improvement");
  // round 1 of the new user's run covers the swaps' rounds 0 to 4, of 40
  CHECK(gs::master::iterations_text(0, 4, 40) == "iterations 0-4 of 40");
  CHECK(gs::master::iterations_text(40, 40, 40) == "iteration 40 of 40");
  CHECK(gs::master::iterations_text(5, 9, 0) == "iterations 5-9");
}
