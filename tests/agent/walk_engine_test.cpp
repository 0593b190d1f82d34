#include "agent/walk/walk_engine.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>

using gs::agent::walk::GaitParams;
using gs::agent::walk::LegGeometry;
using gs::agent::walk::StepRequest;
using gs::agent::walk::WalkEngine;
using gs::agent::walk::WalkTargets;

namespace {

const LegGeometry& type0() {
  static const LegGeometry g = LegGeometry::from_model(gs::model::nao_models().type(0));
  return g;
}

// worst |ZMP(Eq. 3/4 of the CoM sampled from the engine) - reference| over t in [from, to], and at t = 0
struct ZmpCheck {
  double inner = 0.0;
  double first = 0.0;
  double last = 0.0;
};

ZmpCheck recompute_zmp(WalkEngine& e, double from) {
  const double dt = e.options().plan_dt;
  const auto n = static_cast<long>(e.end_time() / dt);
  std::vector<WalkTargets> w;
  for (long i = 0; i <= n + 1; ++i) w.push_back(e.targets_at(static_cast<double>(i) * dt));
  ZmpCheck c;
  for (long i = 0; i <= n; ++i) {
    // independent: the CoM's second differences, the vertical acceleration included (Eqs. 3/4)
    const auto& m = w[static_cast<std::size_t>(i == 0 ? 0 : i - 1)];
    const auto& o = w[static_cast<std::size_t>(i)];
    const auto& p = w[static_cast<std::size_t>(i + 1)];
    const Eigen::Vector3d acc = (m.com - 2.0 * o.com + p.com) / (dt * dt);
    const Eigen::Vector2d zmp = o.com.head<2>() - o.com.z() * acc.head<2>() / (gs::agent::walk::gravity + acc.z());
    const double err = (zmp - o.zmp_ref).norm();
    if (i == 0) c.first = err;
    if (i == n) c.last = err;
    if (o.t >= from && i < n) c.inner = std::max(c.inner, err);
  }
  return c;
}

}  // namespace

TEST_CASE("the ZMP recomputed from the solved CoM by Eqs. 3/4 matches the reference within 1 mm", "[unit][engine]") {
  struct Case {
    const char* gait;
    StepRequest request;
  };
  for (const Case& k : {Case{"constant-height", {0.1, 0.0, 0.0}}, Case{"default", {0.08, 0.0, 0.0}},
                        Case{"default", {0.04, 0.03, 0.2}}, Case{"default", {-0.05, -0.04, -0.25}}}) {
    WalkEngine e(gs::agent::walk::gait_preset(k.gait), type0(), k.request, 12);
    const ZmpCheck c = recompute_zmp(e, 0.02);
    INFO(k.gait << " request " << k.request.forward << " " << k.request.lateral << " " << k.request.turn);
    std::cout << "walk_engine_test " << k.gait << " (" << k.request.forward << ", " << k.request.lateral << ", "
              << k.request.turn << "): ZMP error inner " << 1000 * c.inner << " mm, at t = 0 " << 1000 * c.first
              << " mm, at the end " << 1000 * c.last << " mm\n";
    CHECK(c.inner < 1e-3);
    // the ends: the pinned standing CoM takes a small velocity step at t = 0 (one sample's spike),
    // and the plan ends at rest
    CHECK(c.first < 0.06);
    CHECK(c.last < 1e-4);
  }
}

TEST_CASE("the engine's own zmp column is Eqs. 3/4 of its CoM and stays finite for Table 2", "[unit][engine]") {
  WalkEngine e(gs::agent::walk::gait_preset("table2"), type0(), StepRequest{0.141, 0.0, 0.0}, 10);
  CHECK_FALSE(e.feasibility().feasible);
  CHECK_THAT(e.feasibility().reason, Catch::Contains("g + cdd_z"));
  for (double t = 0.0; t <= e.end_time(); t += 0.02) {
    const auto w = e.targets_at(t);
    REQUIRE(std::isfinite(w.com.x()));
    REQUIRE(std::isfinite(w.com.y()));
    REQUIRE(std::isfinite(w.zmp.x()));
    REQUIRE(std::isfinite(w.zmp.y()));
    for (double q : w.joints) REQUIRE(std::isfinite(q));
  }
  CHECK(e.clamped_samples() > 0);
  // with the clamped pendulum the solved CoM still tracks the reference (the clamp is in h only)
  double worst = 0.0;
  for (double t = 0.1; t < e.end_time() - 0.1; t += 0.005) worst = std::max(worst, (e.targets_at(t).zmp - e.targets_at(t).zmp_ref).norm());
  CHECK(worst < 2e-3);
}

TEST_CASE("the walk starts from and ends in the standing pose, CoM at rest over the middle of the feet", "[unit][engine]") {
  const GaitParams p;
  const auto stand = gs::agent::walk::standing_pose(p, type0());
  WalkEngine e(p, type0(), StepRequest{0.06, 0.0, 0.0}, 8);
  const auto w0 = e.targets_at(0.0);
  for (std::size_t i = 0; i < 12; ++i) CHECK(w0.joints[i] == Approx(stand.joints[i]).margin(1e-12));
  // symmetric legs (hip roll and ankle roll mirror, pitch equal), bent knees, pelvis at a0 + 0.05
  CHECK(stand.joints[2] == Approx(stand.joints[8]).margin(1e-12));
  CHECK(stand.joints[3] == Approx(stand.joints[9]).margin(1e-12));
  CHECK(stand.joints[1] == Approx(-stand.joints[7]).margin(1e-12));
  CHECK(stand.joints[3] < -0.3);
  CHECK(stand.pelvis.z() == Approx(p.a0 + 0.05));
  CHECK(stand.reachable);
  CHECK(stand.within_limits);
  CHECK(stand.phase == gs::agent::walk::SupportPhase::stand);
  // the pendulum height: the model's whole-body CoM above the ground in that pose
  CHECK(stand.com.z() == Approx(p.a0 + e.pendulum_offset()));
  CHECK(e.pendulum_offset() > 0.05);
  CHECK(e.pendulum_offset() < 0.12);
  // the end: feet together 8 steps ahead, CoM at rest above their middle
  const auto end = e.targets_at(e.end_time());
  const auto before = e.targets_at(e.end_time() - 0.05);
  CHECK(end.com.x() == Approx(0.5 * (end.left.x + end.right.x)).margin(1e-3));
  CHECK(end.com.x() == Approx(8 * 0.06).margin(1e-3));
  CHECK((end.com - before.com).norm() < 5e-4);
}

TEST_CASE("feet, phases and joint angles are consistent with each other", "[unit][engine]") {
  const GaitParams p;
  WalkEngine e(p, type0(), StepRequest{0.06, 0.02, 0.1}, 8);
  const auto ds = e.double_support_starts();
  REQUIRE(ds.size() == 9);
  for (double t : ds) {
    const auto w = e.targets_at(t + 1e-9);
    CHECK(w.phase == gs::agent::walk::SupportPhase::double_support);
    CHECK(w.phase_start == Approx(t));
    CHECK(w.left.z == 0.0);
    CHECK(w.right.z == 0.0);
  }
  int single = 0;
  for (double t = 0.0; t <= e.end_time(); t += 0.02) {
    const auto w = e.targets_at(t);
    REQUIRE(w.reachable);
    REQUIRE(w.within_limits);
    if (w.phase == gs::agent::walk::SupportPhase::single_support) {
      ++single;
      const auto& support = w.support == gs::agent::walk::Side::left ? w.left : w.right;
      CHECK(support.z == 0.0);
    }
    // FK of the output angles from the torso puts each sole where the plan has it
    const Eigen::Matrix3d rt = Eigen::AngleAxisd(w.torso_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (gs::agent::walk::Side side : {gs::agent::walk::Side::left, gs::agent::walk::Side::right}) {
      const std::size_t base = side == gs::agent::walk::Side::left ? 0 : 6;
      gs::agent::walk::LegAngles q{};
      for (std::size_t i = 0; i < 6; ++i) q[i] = w.joints[base + i];
      const Eigen::Vector3d sole = w.torso + rt * gs::agent::walk::leg_fk(type0(), side, q).translation();
      const auto& f = side == gs::agent::walk::Side::left ? w.left : w.right;
      CHECK((sole - Eigen::Vector3d(f.x, f.y, f.z)).norm() < 1e-9);
    }
  }
  CHECK(single > 50);
}

TEST_CASE("the engine rejects bad parameters and options naming them", "[unit][engine]") {
  GaitParams p;
  p.step_period = -0.2;
  CHECK_THROWS_WITH(WalkEngine(p, type0(), StepRequest{}, 3), Catch::Contains("Ts"));
  gs::agent::walk::WalkOptions o;
  o.preview_steps = 2;
  CHECK_THROWS_WITH(WalkEngine(GaitParams{}, type0(), StepRequest{}, 3, o), Catch::Contains("preview_steps"));
  CHECK_THROWS_WITH(WalkEngine(GaitParams{}, type0(), StepRequest{0.5, 0, 0}, 3), Catch::Contains("forward"));
}

TEST_CASE("every robot type stands and walks within its joint limits on the default gait", "[unit][engine]") {
  for (const auto& type : gs::model::nao_models().types) {
    const auto g = LegGeometry::from_model(type);
    WalkEngine e(GaitParams{}, g, StepRequest{0.06, 0.0, 0.0}, 6);
    int bad = 0;
    for (double t = 0.0; t <= e.end_time(); t += 0.02) {
      const auto w = e.targets_at(t);
      if (!(w.reachable && w.within_limits)) ++bad;
    }
    INFO("type " << type.id);
    CHECK(bad == 0);
  }
}

TEST_CASE("a new request changes only the steps not planned yet", "[unit][engine]") {
  const GaitParams p;
  WalkEngine e(p, type0(), StepRequest{0.06, 0.0, 0.0}, 20);
  WalkEngine ref(p, type0(), StepRequest{0.06, 0.0, 0.0}, 20);
  std::vector<WalkTargets> before;
  for (double t = 0.0; t <= 1.5; t += 0.02) before.push_back(e.targets_at(t));
  const std::size_t steps_before = e.footsteps().steps.size();
  REQUIRE(e.set_request(StepRequest{0.04, 0.0, 0.2}, 6));
  const auto& plan = e.footsteps();
  CHECK(plan.steps.size() < steps_before);
  // the past is unchanged
  for (const auto& w : before) {
    const auto again = e.targets_at(w.t);
    CHECK((again.com - w.com).norm() < 1e-12);
    CHECK(again.joints == w.joints);
  }
  // the future follows the new request: 6 turning steps of 0.2 rad end with the feet at 1.2 rad
  CHECK(plan.final_foot(gs::agent::walk::Side::left).theta == Approx(1.2));
  CHECK(plan.final_foot(gs::agent::walk::Side::right).theta == Approx(1.2));
  // the CoM stays continuous and the ZMP tracks the reference except briefly after the change
  const double dt = e.options().plan_dt;
  double worst = 0.0, worst_late = 0.0;
  Eigen::Vector3d last = e.targets_at(0.0).com;
  for (double t = dt; t <= e.end_time(); t += dt) {
    const auto w = e.targets_at(t);
    CHECK((w.com - last).norm() < 0.005);
    last = w.com;
    const double err = (w.zmp - w.zmp_ref).norm();
    worst = std::max(worst, err);
    if (t > 2.5) worst_late = std::max(worst_late, err);
    REQUIRE(w.reachable);
    REQUIRE(w.within_limits);
  }
  std::cout << "walk_engine_test set_request: ZMP error around the change " << 1000 * worst << " mm, later "
            << 1000 * worst_late << " mm\n";
  // one sample's spike where the new future meets the planned CoM (change_delay = 1 step)
  CHECK(worst < 0.05);
  CHECK(worst_late < 1e-3);
  // the closing step cannot be undone
  CHECK(e.targets_at(e.end_time()).phase == gs::agent::walk::SupportPhase::stand);
  CHECK_FALSE(e.set_request(StepRequest{0.06, 0.0, 0.0}, 4));
  CHECK_THROWS_WITH(e.set_request(StepRequest{0.5, 0.0, 0.0}, 4), Catch::Contains("forward"));
}
