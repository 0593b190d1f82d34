#include "agent/runtime/walk_controller.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "agent/runtime/goto_steer.hpp"
#include "common/robot_model.hpp"

using gs::agent::runtime::StepDecision;
using gs::agent::runtime::WalkController;
namespace walk = gs::agent::walk;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kCycle = 0.02;

const walk::GaitParams& gait() {
  static const walk::GaitParams g = walk::gait_preset("default");
  return g;
}

const walk::LegGeometry& geometry() {
  static const walk::LegGeometry g = walk::LegGeometry::from_model(gs::model::nao_models().type(0));
  return g;
}

}  // namespace

TEST_CASE("walk controller: a course that keeps every step walks the plan of an engine built with the request, bit for bit",
          "[unit][walk_controller]") {
  // the paper's trial is this course: its walk must not change by going through the controller
  const walk::StepRequest request{0.06, 0.0, 0.0};
  const walk::WalkOptions timing;
  WalkController controller(gait(), geometry(), timing);
  controller.begin(request, 12);
  walk::WalkEngine reference(gait(), geometry(), request, 12, timing);
  std::vector<int> due;
  int cycles = 0;
  for (double t = 0.0; !controller.ended(t); t += kCycle, ++cycles) {
    const walk::WalkTargets& a = controller.observe(t, 0.01 * std::sin(t));
    const walk::WalkTargets b = reference.targets_at(t);
    REQUIRE(a.joints == b.joints);
    REQUIRE(a.com == b.com);
    REQUIRE(a.step == b.step);
    if (controller.step_due()) {
      due.push_back(a.step);
      CHECK_FALSE(controller.decide(StepDecision::keep()));
    }
  }
  CHECK(cycles > 100);
  CHECK(controller.request().forward == 0.06);
  // every step of the plan comes due once, in order (the closing step too: the course could still change it)
  const int planned = static_cast<int>(reference.footsteps().steps.size());
  REQUIRE(static_cast<int>(due.size()) == planned);
  for (int k = 0; k < planned; ++k) CHECK(due[static_cast<std::size_t>(k)] == k);
  CHECK(controller.steps_lifted(1e9) == planned);
  CHECK(controller.walks() == 1);
}

TEST_CASE("walk controller: a request re-plans the steps not committed: steps_ahead of them, then the closing step",
          "[unit][walk_controller]") {
  const walk::WalkOptions timing;
  WalkController controller(gait(), geometry(), timing, 4);
  controller.begin({0.06, 0.0, 0.0}, 30);
  double t = 0.0;
  for (; !(controller.step_due() && controller.now().step == 3); t += kCycle) (void)controller.observe(t);
  const walk::StepRequest turn{0.04, 0.0, 10.0 * kDeg};
  REQUIRE(controller.decide(StepDecision::to(turn)));
  CHECK(controller.request().turn == turn.turn);
  // decided as step 3 lifts off: steps 0-4 are committed (the CoM planned to step 4's single
  // support, plus change_delay 1 step) and stay those of the 30-step plan; then 4 steps of the
  // request and the closing step: 10 in all
  walk::WalkEngine before(gait(), geometry(), {0.06, 0.0, 0.0}, 30, timing);
  const auto& steps = controller.engine().footsteps().steps;
  REQUIRE(steps.size() == 10);
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(steps[k].to.x == before.footsteps().steps[k].to.x);
    CHECK(steps[k].to.theta == 0.0);
  }
  CHECK(steps[5].to.x - steps[4].to.x == Approx(0.04).epsilon(1e-9));  // the first new step: the outer foot, no turn yet
  // walked to its end: the feet end up turned by the 4 turning steps, 40 deg
  for (; !controller.ended(t); t += kCycle) (void)controller.observe(t);
  const walk::WalkTargets last = controller.observe(t);
  CHECK(last.left.yaw == Approx(40.0 * kDeg).margin(1e-9));
  CHECK(last.right.yaw == Approx(40.0 * kDeg).margin(1e-9));
}

TEST_CASE("walk controller: the forward step speeds up by at most `speedup` of Ds per step, when the course asks",
          "[unit][walk_controller]") {
  const walk::WalkOptions timing;
  const double ds = gait().step_length;
  WalkController controller(gait(), geometry(), timing, 4, 0.05);
  controller.begin({0.5 * ds, 0.0, 0.0}, 20);
  std::vector<double> taken;
  for (double t = 0.0; taken.size() < 4; t += kCycle) {
    (void)controller.observe(t);
    if (controller.step_due() && controller.decide(StepDecision::to({ds, 0.0, 0.0}))) taken.push_back(controller.request().forward);
  }
  for (std::size_t k = 0; k < taken.size(); ++k) CHECK(taken[k] == Approx((0.5 + 0.05 * double(k + 1)) * ds).epsilon(1e-12));
  // unlimited (turning in place, stepping onto a point): the whole request at once
  WalkController free_step(gait(), geometry(), timing, 4, 0.05);
  free_step.begin({0.5 * ds, 0.0, 0.0}, 20);
  for (double t = 0.0;; t += kCycle) {
    (void)free_step.observe(t);
    if (free_step.step_due() && free_step.decide(StepDecision::to({ds, 0.0, 0.0}, false))) break;
  }
  CHECK(free_step.request().forward == ds);
}

TEST_CASE("walk controller: closing ends the walk early, and no step comes due after it", "[unit][walk_controller]") {
  const walk::WalkOptions timing;
  WalkController full(gait(), geometry(), timing), closed(gait(), geometry(), timing);
  full.begin({0.06, 0.0, 0.0}, 20);
  closed.begin({0.06, 0.0, 0.0}, 20);
  double t = 0.0;
  bool closed_now = false;
  int due_after = 0;
  for (; !closed.ended(t); t += kCycle) {
    (void)closed.observe(t);
    if (closed.step_due()) {
      if (closed_now) ++due_after;
      if (closed.now().step == 2) {
        CHECK_FALSE(closed.decide(StepDecision::close()));
        closed_now = true;
      }
    }
  }
  CHECK(closed.closing());
  CHECK(due_after == 0);
  CHECK(closed.engine().end_time() < full.engine().end_time() - 10 * (gait().step_period + gait().double_support));
  // a walk of no steps closes at once: nothing is due
  WalkController stand(gait(), geometry(), timing);
  stand.begin({}, 0);
  CHECK(stand.closing());
  for (double s = 0.0; !stand.ended(s); s += kCycle) {
    (void)stand.observe(s);
    CHECK_FALSE(stand.step_due());
  }
}

TEST_CASE("walk controller: steady takes the measured heading's mean offset from the plan's, ahead moves a pose by the "
          "plan's motion, in its own frame",
          "[unit][walk_controller]") {
  const walk::WalkOptions timing;
  WalkController controller(gait(), geometry(), timing);
  controller.begin({0.06, 0.0, 0.0}, 20);
  const double stride = 2.0 * (gait().step_period + gait().double_support);
  double t = 0.0;
  // a measured heading 0.3 rad off the plan's, whatever the plan's yaw does: the mean offset is 0.3
  for (; t < 2.0; t += kCycle) (void)controller.observe(t, controller.engine().targets_at(t).torso_yaw + 0.3);
  walk::Pose2 s = controller.steady({1.0, 2.0});
  CHECK(s.x == 1.0);
  CHECK(s.y == 2.0);
  CHECK(s.theta == Approx(walk::wrap_angle(controller.now().torso_yaw + 0.3)).margin(1e-12));
  // only the last stride counts: a new offset replaces the old one within a stride
  for (const double end = t + stride + kCycle; t < end; t += kCycle)
    (void)controller.observe(t, controller.engine().targets_at(t).torso_yaw - 0.2);
  CHECK(controller.steady({0.0, 0.0}).theta == Approx(walk::wrap_angle(controller.now().torso_yaw - 0.2)).margin(1e-12));

  // ahead: straight forward, the committed steps carry a pose facing +x along +x and one facing
  // +y along +y by the same distance, within the plan's stride and change delay
  const walk::Pose2 ax = controller.ahead({0.0, 0.0, 0.0});
  const walk::Pose2 ay = controller.ahead({5.0, -1.0, std::numbers::pi / 2});
  CHECK(ax.x > 0.02);
  CHECK(ax.x < (1.0 + 0.5 + timing.change_delay) * 0.06 + 1e-9);
  CHECK(std::abs(ax.y) < 0.01);  // the torso's sway now against the feet's midpoint later
  // the same body-frame motion (dx, dy) turned by 90 deg: (-dy, dx)
  CHECK(ay.x == Approx(5.0 - ax.y).margin(1e-12));
  CHECK(ay.y == Approx(-1.0 + ax.x).margin(1e-12));
  CHECK(ay.theta == Approx(std::numbers::pi / 2).margin(1e-9));
}

TEST_CASE("walk controller: bad settings are named", "[unit][walk_controller]") {
  const walk::WalkOptions timing;
  auto message = [&](int steps_ahead, double speedup) {
    try {
      WalkController c(gait(), geometry(), timing, steps_ahead, speedup);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(message(0, 0.0), Catch::Contains("steps_ahead = 0"));
  CHECK_THAT(message(4, 1.5), Catch::Contains("speedup"));
  WalkController c(gait(), geometry(), timing);
  CHECK_THROWS_AS(c.begin({1.0, 0.0, 0.0}, 4), std::invalid_argument);  // beyond Ds
}
