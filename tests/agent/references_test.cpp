#include "agent/walk/references.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using gs::agent::walk::StepRequest;

TEST_CASE("the ZMP reference follows Eq. 2 in single support and is continuous", "[unit][references]") {
  gs::agent::walk::GaitParams p;
  p.zmp_heel = -0.02;
  p.zmp_toe = 0.03;
  p.zmp_offset = 0.005;
  const auto plan = gs::agent::walk::plan_footsteps(p, StepRequest{0.06, 0.0, 0.0}, 4);
  const auto& st = plan.steps[1];
  // heel end at lift-off, toe end at landing, linear in between, lateral at the foot centre
  const Eigen::Vector2d a = gs::agent::walk::zmp_reference(plan, p, st.lift);
  const Eigen::Vector2d m = gs::agent::walk::zmp_reference(plan, p, st.lift + 0.5 * p.step_period);
  const Eigen::Vector2d b = gs::agent::walk::zmp_reference(plan, p, st.land - 1e-12);
  CHECK(a.x() == Approx(st.support.x - 0.02 + 0.005));
  CHECK(m.x() == Approx(st.support.x + 0.005 + 0.005));
  CHECK(b.x() == Approx(st.support.x + 0.03 + 0.005));
  CHECK(a.y() == Approx(st.support.y));
  CHECK(b.y() == Approx(st.support.y));
  // standing: the middle of the feet
  CHECK(gs::agent::walk::zmp_reference(plan, p, 0.0).norm() == Approx(0.005));
  // no jumps anywhere: the fastest part is the lateral transfer in double support, a Hermite
  // curve whose peak rate is 1.5 Dw / Td = 4.1 mm per ms
  double worst = 0.0;
  for (double t = 0.0; t < plan.end_time; t += 0.001)
    worst = std::max(worst, (gs::agent::walk::zmp_reference(plan, p, t + 0.001) - gs::agent::walk::zmp_reference(plan, p, t)).norm());
  CHECK(worst < 0.0045);
  CHECK(worst > 0.0035);
}

TEST_CASE("the vertical CoM follows Eq. 1 in single support and is C1 across the bridges", "[unit][references]") {
  const auto p = gs::agent::walk::gait_preset("table2");
  const auto plan = gs::agent::walk::plan_footsteps(p, StepRequest{0.1, 0.0, 0.0}, 5);
  const auto& st = plan.steps[2];
  CHECK(gs::agent::walk::com_height(plan, p, st.lift + 0.05).z == Approx(p.height(0.05)));
  CHECK(gs::agent::walk::com_height(plan, p, st.lift + 0.05).accel == Approx(p.height_accel(0.05)));
  // value and rate continuous at every phase boundary
  for (const auto& s : plan.steps) {
    for (double tb : {s.lift, s.land, s.next}) {
      const auto before = gs::agent::walk::com_height(plan, p, tb - 1e-9), after = gs::agent::walk::com_height(plan, p, tb + 1e-9);
      CHECK(after.z == Approx(before.z).margin(1e-7));
      CHECK(after.rate == Approx(before.rate).margin(1e-5));
    }
  }
  CHECK(gs::agent::walk::com_height(plan, p, 0.0).z == p.a0);
  CHECK(gs::agent::walk::com_height(plan, p, plan.end_time).z == p.a0);
}

TEST_CASE("Table 2's vertical trajectory is reported infeasible with a reason, constant height is feasible", "[unit][references]") {
  const auto t2 = gs::agent::walk::check_vertical(gs::agent::walk::gait_preset("table2"));
  CHECK_FALSE(t2.feasible);
  CHECK_THAT(t2.reason, Catch::Contains("g + cdd_z") && Catch::Contains("single support"));
  // g + 2 a2 = 9.81 - 17.58 at lift-off; unloaded for t < 0.014 s and t > 0.154 s (walk notes)
  CHECK(t2.min_support_accel == Approx(9.81 - 2 * 8.7899).margin(1e-3));
  CHECK(t2.infeasible_time == Approx(0.014 + (0.168 - 0.154)).margin(1.5e-3));
  CHECK(t2.min_height == Approx(0.184).margin(1e-3));
  CHECK(std::isfinite(t2.max_height));
  const auto ch = gs::agent::walk::check_vertical(gs::agent::walk::gait_preset("constant-height"));
  CHECK(ch.feasible);
  CHECK(ch.reason.empty());
  CHECK(ch.min_support_accel == Approx(9.81));
  // a symmetric bump c_z = a0 + k t (Ts - t) has cdd_z = -2k in single support: near the
  // boundary 2k = g it flips from feasible to infeasible
  auto bump = [](double k) {
    auto p = gs::agent::walk::gait_preset("constant-height");
    p.a1 = k * p.step_period;
    p.a2 = -k;
    return p;
  };
  const auto below = gs::agent::walk::check_vertical(bump(4.85));
  CHECK(below.feasible);
  CHECK(below.min_support_accel == Approx(9.81 - 9.7).margin(1e-9));
  const auto above = gs::agent::walk::check_vertical(bump(4.95));
  CHECK_FALSE(above.feasible);
  CHECK(above.min_support_accel == Approx(9.81 - 9.9).margin(1e-9));
  CHECK(above.infeasible_time == Approx(0.168).margin(1e-4));
  CHECK_THAT(above.reason, Catch::Contains("-0.09"));
}
