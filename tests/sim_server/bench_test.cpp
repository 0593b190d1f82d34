#include "sim_server/bench.hpp"

#include <catch2/catch.hpp>

TEST_CASE("the benchmark steps moving robots and reports consistent figures", "[unit][bench]") {
  const auto model = gs::sim::physics::make_sim_model();
  const auto r = gs::sim::run_bench(model, 2, 50, 1);
  CHECK(r.cycles == 50);
  CHECK(r.fault_resets == 0);
  CHECK(r.real_time_factor == Approx(r.cycles_per_second * 0.02));
  CHECK(r.ode_share > 0.0);
  CHECK(r.ode_share <= 1.0);
  CHECK_THROWS_WITH(gs::sim::run_bench(model, 0, 10, 1), Catch::Contains("robots"));
}
