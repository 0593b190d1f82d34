#include "agent/walk/footsteps.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using gs::agent::walk::Side;
using gs::agent::walk::StepRequest;

TEST_CASE("a forward walk puts the footholds one step length apart and closes the feet", "[unit][footsteps]") {
  const auto params = gs::agent::walk::GaitParams{};
  const gs::agent::walk::PlanTiming timing;
  const auto plan = gs::agent::walk::plan_footsteps(params, StepRequest{0.07, 0.0, 0.0}, 6, timing);
  REQUIRE(plan.steps.size() == 7);  // 6 steps + the closing one
  CHECK(plan.left0.y == Approx(0.055));
  CHECK(plan.right0.y == Approx(-0.055));
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const auto& s = plan.steps[k];
    INFO("step " << k);
    CHECK(s.swing == (k % 2 == 0 ? Side::left : Side::right));
    CHECK(s.to.x == Approx(0.07 * static_cast<double>(std::min<std::size_t>(k + 1, 6))));
    CHECK(std::abs(s.to.y - s.support.y) == Approx(params.step_width));
    CHECK(s.land - s.lift == Approx(params.step_period));
    if (k + 1 < plan.steps.size()) CHECK(s.next - s.land == Approx(params.double_support));
  }
  CHECK(plan.steps.front().lift == Approx(timing.start_hold + timing.start_shift));
  CHECK(plan.final_foot(Side::left).x == Approx(plan.final_foot(Side::right).x));
  CHECK(plan.end_time == Approx(plan.steps.back().land + timing.stop_shift + timing.stop_hold));
  CHECK(plan.step_at(0.0) == -1);
  CHECK(plan.step_at(plan.steps[3].lift + 0.01) == 3);
  CHECK(plan.step_at(plan.end_time) == -1);
}

TEST_CASE("lateral and turning walks lead with the foot on the side of the motion", "[unit][footsteps]") {
  const auto params = gs::agent::walk::GaitParams{};
  // to the right: the right foot steps out 2*lateral, the left closes to Dw
  const auto side = gs::agent::walk::plan_footsteps(params, StepRequest{0.0, -0.03, 0.0}, 4);
  CHECK(side.steps[0].swing == Side::right);
  CHECK(side.steps[0].support.y - side.steps[0].to.y == Approx(params.step_width + 0.06));
  CHECK(side.steps[1].to.y - side.steps[1].support.y == Approx(params.step_width));
  const double mid = 0.5 * (side.final_foot(Side::left).y + side.final_foot(Side::right).y);
  CHECK(mid == Approx(-0.03 * 4));
  // turning left by 10 deg per step: 4 steps turn the body 40 deg, the feet end parallel
  const double turn = 10.0 * std::numbers::pi / 180.0;
  const auto t = gs::agent::walk::plan_footsteps(params, StepRequest{0.0, 0.0, turn}, 4);
  CHECK(t.steps[0].swing == Side::left);
  CHECK(t.steps[0].to.theta == Approx(2 * turn));
  CHECK(t.final_foot(Side::left).theta == Approx(4 * turn));
  CHECK(t.final_foot(Side::right).theta == Approx(4 * turn));
  // the feet end side by side at width Dw
  const auto l = t.final_foot(Side::left), r = t.final_foot(Side::right);
  CHECK(std::hypot(l.x - r.x, l.y - r.y) == Approx(params.step_width));
}

TEST_CASE("requests beyond the gait's limits are rejected naming the field", "[unit][footsteps]") {
  const auto params = gs::agent::walk::GaitParams{};
  CHECK_THROWS_WITH(gs::agent::walk::plan_footsteps(params, StepRequest{0.5, 0, 0}, 3), Catch::Contains("forward"));
  CHECK_THROWS_WITH(gs::agent::walk::plan_footsteps(params, StepRequest{0, 0.05, 0}, 3), Catch::Contains("lateral"));
  CHECK_THROWS_WITH(gs::agent::walk::plan_footsteps(params, StepRequest{0, 0, 0.3}, 3), Catch::Contains("turn"));
  CHECK_THROWS_WITH(gs::agent::walk::plan_footsteps(params, StepRequest{NAN, 0, 0}, 3), Catch::Contains("forward"));
  CHECK_THROWS_WITH(gs::agent::walk::plan_footsteps(params, StepRequest{}, -1), Catch::Contains("-1"));
  CHECK(gs::agent::walk::plan_footsteps(params, StepRequest{}, 0).steps.empty());
}
