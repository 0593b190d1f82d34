// The state estimator's torso attitude (gyro integrated, pulled towards the accelerometer)
// against the simulator's own torso rotation, and the sign conventions of the feedback that
// uses it, on gaitswarm-sim over loopback.
#include "agent/runtime/robot_state.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "../support/sim_fixture.hpp"
#include "agent/runtime/joint_control.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"
#include "agent/runtime/trial.hpp"

using namespace std::chrono_literals;
using gs::testing::SimFixture;

namespace {

// the torso's pitch and roll as the physics has them: the world's up in the torso body frame
// (model axes x right, y forward, z up), turned into the walk's torso frame
std::pair<double, double> true_attitude(SimFixture& sim) {
  const Eigen::Matrix3d rot =
      sim.on_world([](const gs::sim::physics::World& w) { return w.body_state(w.robots().at(0), 0).rot; });
  const Eigen::Vector3d up = gs::agent::runtime::StateEstimator::from_model_axes(rot.transpose() * Eigen::Vector3d::UnitZ());
  return {std::atan2(-up.x(), up.z()), std::atan2(up.y(), up.z())};
}

}  // namespace

TEST_CASE("the estimated torso pitch and roll follow the simulator's torso while it bows and walks", "[e2e][attitude]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::SessionOptions so;
  so.port = sim.agent_port();
  so.team = "Test";
  gs::agent::runtime::AgentSession session(so);
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  const auto gait = gs::agent::walk::gait_preset("default");
  REQUIRE(gs::agent::runtime::stand_still(session, &trainer, gait, gs::agent::runtime::TrialOptions{}, 0.5));

  // bow (both hip pitches) then sway (both hip and ankle rolls) around the standing pose
  const auto& type = session.robot_type();
  const auto stand = gs::agent::walk::standing_pose(gait, gs::agent::walk::LegGeometry::from_model(type));
  gs::agent::runtime::JointController control(type, gs::agent::runtime::JointControlOptions{});
  std::vector<double> targets(type.joints.size(), 0.0);
  auto joint = [&](const char* name) { return static_cast<std::size_t>(type.joint_index(name)); };
  double max_pitch = 0.0, min_pitch = 0.0, max_roll = 0.0, min_roll = 0.0, sq = 0.0;
  int n = 0;
  for (int c = 0; c < 150; ++c) {
    const double phase = std::sin(2.0 * std::numbers::pi * c / 75.0);
    for (std::size_t k = 0; k < 12; ++k) targets[joint(std::string(gs::agent::walk::leg_joint_names[k]).c_str())] = stand.joints[k];
    // hip flexion tilts the torso forward over the legs
    targets[joint("llj3")] += 0.25 * phase;
    targets[joint("rlj3")] += 0.25 * phase;
    session.step(control.commands(targets, session.state().joint_angle));
    trainer.drain();
    const auto [pitch, roll] = true_attitude(sim);
    const auto& s = session.state();
    sq += (s.pitch - pitch) * (s.pitch - pitch) + (s.roll - roll) * (s.roll - roll);
    ++n;
    max_pitch = std::max(max_pitch, pitch);
    min_pitch = std::min(min_pitch, pitch);
    max_roll = std::max(max_roll, roll);
    min_roll = std::min(min_roll, roll);
    INFO("cycle " << c << ": estimated pitch " << s.pitch << " roll " << s.roll << ", true " << pitch << " " << roll);
    CHECK(std::abs(s.pitch - pitch) < 0.035);
    CHECK(std::abs(s.roll - roll) < 0.035);
  }
  // the bow really tilted the torso both ways
  CHECK(max_pitch > 0.15);
  CHECK(min_pitch < -0.15);
  CHECK(std::sqrt(sq / n) < 0.015);

  // walking rocks the torso sideways at every step: the roll follows it as well
  gs::agent::runtime::TrialOptions walk;
  walk.duration = 4.0;
  sq = 0.0;
  n = 0;
  walk.observer = [&](const gs::agent::runtime::RobotLink& a, double) {
    const auto [pitch, roll] = true_attitude(sim);
    const auto& s = a.state();
    sq += (s.pitch - pitch) * (s.pitch - pitch) + (s.roll - roll) * (s.roll - roll);
    ++n;
    max_roll = std::max(max_roll, roll);
    min_roll = std::min(min_roll, roll);
    CHECK(std::abs(s.pitch - pitch) < 0.035);
    CHECK(std::abs(s.roll - roll) < 0.035);
  };
  const auto r = gs::agent::runtime::run_trial(session, &trainer, gait, walk);
  CHECK_FALSE(r.fell);
  CHECK(n > 190);
  CHECK(max_roll > 0.025);
  CHECK(min_roll < -0.025);
  CHECK(std::sqrt(sq / n) < 0.015);
}
