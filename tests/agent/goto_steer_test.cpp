#include "agent/runtime/goto_steer.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using gs::agent::runtime::predict_pose;
using gs::agent::runtime::steer;
using gs::agent::runtime::SteerOptions;
using gs::agent::walk::Pose2;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// the default gait's limits: Ds 0.08 m, D_lat 0.04 m, S_theta 15 deg
const gs::agent::walk::GaitParams gait = gs::agent::walk::gait_preset("default");

}  // namespace

TEST_CASE("steer: the limits this test assumes are the default gait's", "[unit][goto]") {
  REQUIRE(gait.step_length == Approx(0.08));
  REQUIRE(gait.lateral_step == Approx(0.04));
  REQUIRE(gait.turn_angle == Approx(15.0 * kDeg));
}

TEST_CASE("steer: a target straight ahead gives full forward steps and no turn", "[unit][goto]") {
  const auto c = steer(Pose2{0, 0, 0}, {15, 0}, gait);
  CHECK_FALSE(c.arrived);
  CHECK(c.distance == Approx(15.0));
  CHECK(c.bearing_error == Approx(0.0).margin(1e-12));
  CHECK(c.request.forward == Approx(0.08));
  CHECK(c.request.lateral == Approx(0.0).margin(1e-12));
  CHECK(c.request.turn == Approx(0.0).margin(1e-12));
}

TEST_CASE("steer: a target 90 deg to the left turns by the gain and walks at min_forward", "[unit][goto]") {
  // e = 90 deg: turn 0.15 * 90 deg = 13.5 deg (below S_theta); forward 0.08 * max(0.3, cos 90 deg = 0) = 0.024
  const auto c = steer(Pose2{0, 0, 0}, {0, 15}, gait);
  CHECK(c.bearing_error == Approx(std::numbers::pi / 2));
  CHECK(c.request.turn == Approx(13.5 * kDeg));
  CHECK(c.request.forward == Approx(0.024));
  CHECK(c.request.lateral == 0.0);
  // to the right: the mirror image
  const auto r = steer(Pose2{0, 0, 0}, {0, -15}, gait);
  CHECK(r.request.turn == Approx(-13.5 * kDeg));
  CHECK(r.request.forward == Approx(0.024));
  // a gain of 0.5 asks for 45 deg: clamped to S_theta
  SteerOptions half;
  half.turn_gain = 0.5;
  CHECK(steer(Pose2{0, 0, 0}, {0, 15}, gait, half).request.turn == Approx(15.0 * kDeg));
}

TEST_CASE("steer: a small heading error is turned by the gain, forward by its cosine", "[unit][goto]") {
  // e = 5 deg, gain 1: turn 5 deg (below S_theta), forward 0.08 cos 5 deg = 0.0796956
  SteerOptions full;
  full.turn_gain = 1.0;
  const auto c = steer(Pose2{0, 0, 0}, {10, 10 * std::tan(5 * kDeg)}, gait, full);
  CHECK(c.request.turn == Approx(5 * kDeg));
  CHECK(c.request.forward == Approx(0.0796956).epsilon(1e-5));
  // the default gain is 0.15: 0.75 deg
  CHECK(steer(Pose2{0, 0, 0}, {10, 10 * std::tan(5 * kDeg)}, gait).request.turn == Approx(0.75 * kDeg));
}

TEST_CASE("steer: the bearing is measured from the robot's heading", "[unit][goto]") {
  // facing +y at (1, 2), the target (1, 5) lies straight ahead; (4, 2) lies 90 deg to the right
  const auto ahead = steer(Pose2{1, 2, std::numbers::pi / 2}, {1, 5}, gait);
  CHECK(ahead.bearing_error == Approx(0.0).margin(1e-12));
  CHECK(ahead.request.forward == Approx(0.08));
  const auto right = steer(Pose2{1, 2, std::numbers::pi / 2}, {4, 2}, gait);
  CHECK(right.bearing_error == Approx(-std::numbers::pi / 2));
  CHECK(right.request.turn == Approx(-13.5 * kDeg));
}

TEST_CASE("steer: a target behind turns at S_theta", "[unit][goto]") {
  const auto c = steer(Pose2{0, 0, 0}, {-3, 0}, gait);
  CHECK(std::abs(c.bearing_error) == Approx(std::numbers::pi));
  CHECK(std::abs(c.request.turn) == Approx(15 * kDeg));
  CHECK(c.request.forward == Approx(0.024));
}

TEST_CASE("steer: close to the target it steps onto it without turning, within Ds and D_lat", "[unit][goto]") {
  // (0.3, 0.3): d = 0.4243 < 0.5; in the body frame 0.3 ahead and 0.3 aside: forward
  // min(0.3, Ds) = 0.08, lateral clamp(0.3) = 0.04, no turn
  SteerOptions no_slow;  // the slow-down has a test of its own
  no_slow.slow_time = 0.0;
  const auto c = steer(Pose2{0, 0, 0}, {0.3, 0.3}, gait, no_slow);
  CHECK(c.distance == Approx(0.424264).epsilon(1e-5));
  CHECK(c.request.forward == Approx(0.08));
  CHECK(c.request.lateral == Approx(0.04));
  CHECK(c.request.turn == 0.0);
  CHECK_FALSE(c.passed);
  // (0.45, 0.02): lateral 0.02, below D_lat
  const auto small = steer(Pose2{0, 0, 0}, {0.45, 0.02}, gait, no_slow);
  CHECK(small.request.lateral == Approx(0.02).epsilon(1e-9));
  CHECK(small.request.forward == Approx(0.08));
  // facing +y at (1, 1), the target (0.75, 1.05) is 0.05 ahead and 0.25 to the left
  const auto turned = steer(Pose2{1, 1, std::numbers::pi / 2}, {0.75, 1.05}, gait, [] {
    SteerOptions o;
    o.arrive_radius = 0.05;
    o.slow_time = 0.0;
    return o;
  }());
  CHECK(turned.request.forward == Approx(0.05));
  CHECK(turned.request.lateral == Approx(0.04));
  // farther than lateral_range: no sidestep, a turn
  const auto far = steer(Pose2{0, 0, 0}, {3, 3}, gait);
  CHECK(far.request.lateral == 0.0);
  CHECK(far.request.turn == Approx(6.75 * kDeg));
}

TEST_CASE("steer: a close target behind is passed, a far one is turned to", "[unit][goto]") {
  // (-0.3, 0.1): d = 0.316 < 0.5 and behind: close the walk
  const auto c = steer(Pose2{0, 0, 0}, {-0.3, 0.1}, gait);
  CHECK(c.passed);
  CHECK_FALSE(c.arrived);
  CHECK(c.request.forward == 0.0);
  CHECK(c.request.turn == 0.0);
  CHECK_FALSE(steer(Pose2{0, 0, 0}, {-3, 0}, gait).passed);
}

TEST_CASE("steer: no forward step past the target, and within the radius it has arrived", "[unit][goto]") {
  SteerOptions tight;
  tight.arrive_radius = 0.01;
  tight.slow_time = 0.0;
  CHECK(steer(Pose2{0, 0, 0}, {0.05, 0}, gait, tight).request.forward == Approx(0.05));
  const auto at = steer(Pose2{0, 0, 0}, {0.1, 0.1}, gait);  // 0.141 m < 0.2 m
  CHECK(at.arrived);
  CHECK(at.request.forward == 0.0);
  CHECK(at.request.lateral == 0.0);
  CHECK(at.request.turn == 0.0);
}

TEST_CASE("steer: within the slow-down's range the forward step shrinks with the distance, down to slow_min", "[unit][goto]") {
  // the default slow_time 0.7 s: R = 0.7 * 0.08 / (0.2 + 0.04) = 0.2333 m for the default gait
  CHECK(steer(Pose2{0, 0, 0}, {0.3, 0}, gait).request.forward == Approx(0.08));
  CHECK(steer(Pose2{0, 0, 0}, {0.21, 0}, gait).request.forward == Approx(0.08 * 0.21 / (0.7 * 0.08 / 0.24)));
  // slow_time 1.8 s: R = 1.8 * 0.08 / 0.24 = 0.6 m (slow_min 0.3)
  SteerOptions six;
  six.slow_time = 1.8;
  // 0.9 m ahead: beyond the range, the full step
  CHECK(steer(Pose2{0, 0, 0}, {0.9, 0}, gait, six).request.forward == Approx(0.08));
  // 0.45 m ahead (close: the target's own offset, capped by the slowed step 0.08 * 0.45 / 0.6 = 0.06)
  CHECK(steer(Pose2{0, 0, 0}, {0.45, 0}, gait, six).request.forward == Approx(0.06));
  // 0.45 m ahead and 0.1 m aside: d = 0.461 (close), forward cap 0.08 * 0.461 / 0.6 = 0.0615, lateral 0.04
  const auto c = steer(Pose2{0, 0, 0}, {0.45, 0.1}, gait, six);
  CHECK(c.request.forward == Approx(0.08 * std::hypot(0.45, 0.1) / 0.6).epsilon(1e-9));
  CHECK(c.request.lateral == Approx(0.04));
  // 0.55 m ahead and 0.1 m aside: d = 0.559 (far): the slowed step times cos e, no sidestep
  const auto f = steer(Pose2{0, 0, 0}, {0.55, 0.1}, gait, six);
  CHECK(f.request.forward == Approx(0.08 * std::hypot(0.55, 0.1) / 0.6 * std::cos(std::atan2(0.1, 0.55))).epsilon(1e-9));
  CHECK(f.request.lateral == 0.0);
  // 0.25 m ahead: 0.08 * 0.25 / 0.6; with slow_min 0.5, 0.21 m ahead gets half of Ds
  CHECK(steer(Pose2{0, 0, 0}, {0.25, 0}, gait, six).request.forward == Approx(0.08 * 0.25 / 0.6));
  SteerOptions half = six;
  half.slow_min = 0.5;
  CHECK(steer(Pose2{0, 0, 0}, {0.21, 0}, gait, half).request.forward == Approx(0.04));
  // far but within the range with a turn (lateral_range 0): min_forward of the slowed step
  SteerOptions turning = six;
  turning.lateral_range = 0.0;
  const auto turn = steer(Pose2{0, 0, 0}, {0.0, 0.48}, gait, turning);  // 90 deg left, d = 0.48
  CHECK(turn.request.forward == Approx(0.08 * 0.8 * 0.3));
  CHECK(turn.request.turn == Approx(13.5 * kDeg));
  // 0 switches it off; a bad slow_min or slow_time is named
  SteerOptions o;
  o.slow_time = 0.0;
  CHECK(steer(Pose2{0, 0, 0}, {0.21, 0}, gait, o).request.forward == Approx(0.08));
  o.slow_min = 0.0;
  CHECK_THROWS_WITH(steer(Pose2{}, {1, 0}, gait, o), Catch::Contains("slow_min"));
  o = SteerOptions{};
  o.slow_time = -1.0;
  CHECK_THROWS_WITH(steer(Pose2{}, {1, 0}, gait, o), Catch::Contains("slow_time"));
}

TEST_CASE("steer: bad options and inputs are rejected by name", "[unit][goto]") {
  SteerOptions o;
  o.turn_gain = 0.0;
  CHECK_THROWS_WITH(steer(Pose2{}, {1, 0}, gait, o), Catch::Contains("turn_gain"));
  o = SteerOptions{};
  o.arrive_radius = -1.0;
  CHECK_THROWS_WITH(steer(Pose2{}, {1, 0}, gait, o), Catch::Contains("arrive_radius"));
  CHECK_THROWS_WITH(steer(Pose2{std::nan(""), 0, 0}, {1, 0}, gait), Catch::Contains("pose"));
  CHECK_THROWS_WITH(steer(Pose2{}, {INFINITY, 0}, gait), Catch::Contains("target"));
}

TEST_CASE("predict_pose applies the plan's own motion to the measured pose", "[unit][goto]") {
  // the plan walks 0.2 m forward and turns 0.1 rad; the robot really faces +y at (1, 1)
  const Pose2 a = predict_pose(Pose2{1, 1, std::numbers::pi / 2}, Pose2{0, 0, 0}, Pose2{0.2, 0, 0.1});
  CHECK(a.x == Approx(1.0).margin(1e-12));
  CHECK(a.y == Approx(1.2));
  CHECK(a.theta == Approx(std::numbers::pi / 2 + 0.1));
  // a plan that faces +y and moves 0.3 m along +y is 0.3 m forward, whatever the plan's frame
  const Pose2 b = predict_pose(Pose2{5, 5, 0}, Pose2{1, 1, std::numbers::pi / 2}, Pose2{1, 1.3, std::numbers::pi / 2});
  CHECK(b.x == Approx(5.3));
  CHECK(b.y == Approx(5.0).margin(1e-12));
  CHECK(b.theta == Approx(0.0).margin(1e-12));
}

TEST_CASE("body_after_step: midpoint and mean heading of the feet after a landing", "[unit][goto]") {
  gs::agent::walk::FootstepPlan plan;
  gs::agent::walk::Footstep st;
  st.support = Pose2{0, -0.055, 0};
  st.to = Pose2{0.08, 0.055, 0.2};
  plan.steps.push_back(st);
  const Pose2 b = gs::agent::runtime::body_after_step(plan, 0);
  CHECK(b.x == Approx(0.04));
  CHECK(b.y == Approx(0.0).margin(1e-12));
  CHECK(b.theta == Approx(0.1));
  CHECK_THROWS_AS(gs::agent::runtime::body_after_step(plan, 1), std::out_of_range);

  // the planner's turning walk: the body turns by the request at every step
  const gs::agent::walk::StepRequest turn{0.04, 0.0, 10 * kDeg};
  const auto walk = gs::agent::walk::plan_footsteps(gait, turn, 6);
  for (std::size_t k = 0; k < 6; ++k)
    CHECK(gs::agent::runtime::body_after_step(walk, k).theta == Approx(gs::agent::walk::wrap_angle((k + 1) * 10 * kDeg)));
}
