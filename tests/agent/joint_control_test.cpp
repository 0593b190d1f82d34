#include "agent/runtime/joint_control.hpp"

#include <catch2/catch.hpp>
#include <cmath>

namespace {

// A joint as the server moves it: the command sent in reply to perception k moves the joint
// between perceptions k + 1 and k + 2 (one cycle of delay on top of the cycle it acts in).
struct DelayedJoint {
  double dt = 0.02;
  double q = 0.0;          // the angle the next perception reports
  double pending = 0.0;    // the command sent with the previous reply (acts next)
  void apply(double command) {
    q += dt * pending;
    pending = command;
  }
};

const gs::model::RobotType& nao() { return gs::model::nao_models().type(0); }

// one joint's command from a controller fed targets and angles for every joint of the type
double command(gs::agent::runtime::JointController& c, std::size_t joint, double target, double measured) {
  std::vector<double> targets(nao().joints.size(), 0.0), angles(nao().joints.size(), 0.0);
  targets[joint] = target;
  angles[joint] = measured;
  return c.commands(targets, angles)[joint].velocity;
}

}  // namespace

TEST_CASE("the prediction of the command in flight removes the overshoot of a step response", "[unit][control]") {
  const auto knee = static_cast<std::size_t>(nao().joint_index("llj4"));
  const double target = -0.1;
  gs::agent::runtime::JointControlOptions o;
  o.kp = 20.0;

  // p = 1, worked by hand: the predicted error shrinks by 1 - kp dt = 0.6 each cycle:
  // v0 = 20 * -0.1 = -2, v1 = 20 * (-0.1 + 0.04) = -1.2, v2 = 20 * (-0.1 + 0.064) = -0.72
  o.predict = 1.0;
  gs::agent::runtime::JointController with(nao(), o);
  DelayedJoint a;
  std::vector<double> v;
  for (int k = 0; k < 40; ++k) {
    v.push_back(command(with, knee, target, a.q));
    a.apply(v.back());
    CHECK(a.q >= target - 1e-12);  // never beyond the target
  }
  CHECK(v[0] == Approx(-2.0));
  CHECK(v[1] == Approx(-1.2));
  CHECK(v[2] == Approx(-0.72));
  CHECK(v[3] == Approx(-0.432));
  CHECK(a.q == Approx(target).margin(1e-6));

  // p = 0 on the same joint: v0 = v1 = -2 (the first command is not seen yet), and it overshoots
  o.predict = 0.0;
  gs::agent::runtime::JointController without(nao(), o);
  DelayedJoint b;
  double lowest = 0.0;
  for (int k = 0; k < 40; ++k) {
    b.apply(command(without, knee, target, b.q));
    lowest = std::min(lowest, b.q);
  }
  CHECK(lowest < target - 0.003);  // -0.104 at k = 4
}

TEST_CASE("with the target two cycles ahead, p = 1 and kp = 1/dt the joint follows a ramp exactly", "[unit][control]") {
  const auto hip = static_cast<std::size_t>(nao().joint_index("rlj3"));
  gs::agent::runtime::JointControlOptions o;
  o.kp = 50.0;
  o.predict = 1.0;
  o.feed_forward = 1.0;
  gs::agent::runtime::JointController c(nao(), o);
  DelayedJoint j;
  const double rate = 2.0;  // rad/s, below the joint's 6.14
  for (int k = 0; k < 30; ++k) {
    // the target for perception k + 2, as the walk takes it with lead = 2 cycles
    const double r = rate * (k + 2) * j.dt;
    j.apply(command(c, hip, r, j.q));
    // after the start-up the angle two perceptions later is the target sent now
    // (j.q is perception k + 1's angle; the command just sent adds dt * pending by k + 2)
    if (k >= 2) CHECK(j.q + j.dt * j.pending == Approx(r).margin(1e-12));
  }
}

TEST_CASE("commands are clamped to the max speed and targets to the limits, and reported", "[unit][control]") {
  const auto knee = static_cast<std::size_t>(nao().joint_index("llj4"));
  gs::agent::runtime::JointController c(nao(), gs::agent::runtime::JointControlOptions{});
  const double v = command(c, knee, -1.0, 0.0);
  CHECK(v == Approx(-nao().joints[knee].max_speed));
  CHECK(c.saturated()[knee]);
  (void)command(c, knee, 0.5, 0.0);  // beyond the knee's 1 degree limit
  CHECK(c.clamped()[knee]);
  CHECK_THROWS_WITH(c.set_predict(1.5), Catch::Contains("predict"));
}
