#include "agent/runtime/walk_driver.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "agent/walk/feedback.hpp"

namespace gs::agent::runtime {

void Perturbation::validate() const {
  auto bad = [](const char* name, double v, const char* range) {
    throw std::invalid_argument(std::string("perturbation ") + name + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(heading >= 0.0 && heading <= 0.5)) bad("heading", heading, "in [0, 0.5] rad");
  if (!(delay >= 0.0 && delay <= 5.0)) bad("delay", delay, "in [0, 5] s");
  if (!(jolt >= 0.0 && jolt <= 0.5)) bad("jolt", jolt, "in [0, 0.5] rad");
  if (!(jolt_length > 0.0 && jolt_length <= 1.0)) bad("jolt_length", jolt_length, "in (0, 1] s");
  if (!(gyro_jitter >= 0.0 && gyro_jitter <= 0.2)) bad("gyro_jitter", gyro_jitter, "in [0, 0.2] rad/s");
  if (!(clock_step >= 0.0 && clock_step <= 0.1)) bad("clock_step", clock_step, "in [0, 0.1] s");
}

PerturbDraws draw_perturbation(const Perturbation& p, double duration) {
  PerturbDraws d;
  if (p.seed == 0) return d;
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  d.heading = p.heading * u(rng);
  d.delay = p.delay * 0.5 * (1.0 + u(rng));
  const double when = 0.5 * (1.0 + u(rng));
  const double sign_pitch = u(rng) < 0.0 ? -1.0 : 1.0, sign_roll = u(rng) < 0.0 ? -1.0 : 1.0;
  if (p.jolt > 0.0 && duration > 2.0) {
    d.jolt_start = 1.0 + when * (duration - 2.0);
    d.jolt_pitch = sign_pitch * p.jolt;
    d.jolt_roll = sign_roll * 0.5 * p.jolt;
  }
  // drawn after the draws above, so that a configuration without them draws as before
  if (p.clock_step > 0.0 && duration > 2.0) {
    d.clock_at = 1.0 + 0.5 * (1.0 + u(rng)) * (duration - 2.0);
    d.clock_step = (u(rng) < 0.0 ? -1.0 : 1.0) * p.clock_step;
  }
  if (p.gyro_jitter > 0.0) d.jitter_seed = rng();
  return d;
}

void WalkSetup::validate(const std::string& what) const {
  auto bad = [&](const char* name, double v, const char* range) {
    throw std::invalid_argument(what + " option " + name + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(settle >= 0.0 && settle <= 60.0)) bad("settle", settle, "in [0, 60] s");
  if (!(prepare >= 0.0 && prepare <= 10.0)) bad("prepare", prepare, "in [0, 10] s");
  if (!(std::abs(start_x) <= 15.0 && std::abs(start_y) <= 10.0))
    throw std::invalid_argument(what + " start (" + std::to_string(start_x) + ", " + std::to_string(start_y) +
                                ") is off the 30 m x 20 m field");
  if (!std::isfinite(start_heading)) bad("start_heading", start_heading, "finite");
  control.validate();
  if (start_hold && !(*start_hold >= 0.0 && *start_hold <= 5.0)) bad("start_hold", *start_hold, "in [0, 5] s");
  if (start_shift && !(*start_shift >= 0.05 && *start_shift <= 5.0)) bad("start_shift", *start_shift, "in [0.05, 5] s");
  if (ramp_steps && !(*ramp_steps >= 0.0 && *ramp_steps <= 50.0)) bad("ramp_steps", *ramp_steps, "in [0, 50]");
  if (kp && !(*kp > 0.0 && *kp <= 50.0)) bad("kp", *kp, "in (0, 50] 1/s");
}

JointControlOptions WalkSetup::control_for(const walk::GaitParams& gait) const {
  return walk_control(control, gait, kp);
}

walk::WalkOptions WalkSetup::timing_for(const walk::GaitParams& gait) const {
  return walk_timing(walk, gait, start_hold, start_shift, ramp_steps);
}

std::array<std::size_t, 12> leg_indices(const model::RobotType& type) {
  std::array<std::size_t, 12> idx{};
  for (std::size_t k = 0; k < 12; ++k) {
    const int i = type.joint_index(walk::leg_joint_names[k]);
    if (i < 0) throw std::runtime_error("robot type has no joint " + std::string(walk::leg_joint_names[k]));
    idx[k] = static_cast<std::size_t>(i);
  }
  return idx;
}

std::array<int, 2> arm_indices(const model::RobotType& type) {
  return {type.joint_index("laj1"), type.joint_index("raj1")};
}

JointControlOptions walk_control(const JointControlOptions& base, const walk::GaitParams& gait,
                                 std::optional<double> kp) {
  JointControlOptions o = base;
  o.kp = kp.value_or(gait.kp);
  o.predict = gait.predict;
  return o;
}

walk::WalkOptions walk_timing(const walk::WalkOptions& base, const walk::GaitParams& gait,
                              std::optional<double> start_hold, std::optional<double> start_shift,
                              std::optional<double> ramp_steps) {
  walk::WalkOptions o = base;
  o.timing.start_hold = start_hold.value_or(gait.start_hold);
  o.timing.start_shift = start_shift.value_or(gait.start_shift);
  o.timing.ramp_steps = static_cast<int>(std::lround(ramp_steps.value_or(gait.ramp_steps)));
  return o;
}

MeasuredLegs measure_legs(const walk::LegGeometry& geometry, const std::array<std::size_t, 12>& legs,
                          const RobotState& s) {
  MeasuredLegs m;
  for (std::size_t k = 0; k < 6; ++k) {
    m.left[k] = s.joint_angle[legs[k]];
    m.right[k] = s.joint_angle[legs[k + 6]];
  }
  m.left_sole = walk::leg_fk(geometry, walk::Side::left, m.left);
  m.right_sole = walk::leg_fk(geometry, walk::Side::right, m.right);
  return m;
}

double measured_xf(const walk::LegGeometry& geometry, const MeasuredLegs& legs, const Eigen::Matrix3d& level) {
  const Eigen::Vector3d com = level * geometry.com(legs.left, legs.right);
  const double feet_x = 0.5 * ((level * legs.left_sole.translation()).x() + (level * legs.right_sole.translation()).x());
  return com.x() - feet_x;
}

WalkDriver::WalkDriver(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait, const WalkSetup& setup)
    : robot_(robot),
      trainer_(trainer),
      gait_(gait),
      geometry_(walk::LegGeometry::from_model(robot.robot_type())),
      legs_(leg_indices(robot.robot_type())),
      arms_(arm_indices(robot.robot_type())),
      timing_(setup.timing_for(gait)),
      stand_(walk::standing_pose(gait, geometry_, timing_)),
      control_(robot.robot_type(), setup.control_for(gait)),
      targets_(robot.robot_type().joints.size(), 0.0) {}

void WalkDriver::aim(const walk::WalkTargets& tg) {
  for (std::size_t k = 0; k < 12; ++k) targets_[legs_[k]] = tg.joints[k];
  for (std::size_t a = 0; a < 2; ++a)
    if (arms_[a] >= 0) targets_[static_cast<std::size_t>(arms_[a])] = tg.arms[a];
}

void WalkDriver::step(const std::vector<proto::Command>& extra) {
  const auto hinges = control_.commands(targets_, robot_.state().joint_angle);
  if (extra.empty()) {
    robot_.step(hinges);
  } else {
    std::vector<proto::Command> all = extra;
    all.insert(all.end(), hinges.begin(), hinges.end());
    robot_.step(all);
  }
  if (trainer_) trainer_->drain();
}

void WalkDriver::hold_stand(double seconds) {
  aim(stand_);
  const int cycles = static_cast<int>(std::lround(seconds / kCycle));
  for (int c = 0; c < cycles; ++c) step();
}

void WalkDriver::blend_to_stand(double seconds) {
  aim(stand_);
  const std::vector<double> from = robot_.state().joint_angle, to = targets_;
  const int cycles = std::max(1, static_cast<int>(std::lround(seconds / kCycle)));
  for (int c = 1; c <= cycles; ++c) {
    const double u = static_cast<double>(c) / cycles, w = u * u * (3.0 - 2.0 * u);
    for (std::size_t i = 0; i < targets_.size(); ++i) targets_[i] = from[i] + w * (to[i] - from[i]);
    step();
  }
}

walk::WalkTargets WalkDriver::command(walk::WalkEngine& engine, const walk::WalkTargets& now, double t,
                                      Eigen::Vector2d* com_error) const {
  const RobotState& s = robot_.state();
  walk::WalkTargets cmd = engine.targets_at(t + gait_.lead);
  if (gait_.k_com != 0.0 || com_error) {
    std::array<double, 12> measured{};
    for (std::size_t k = 0; k < 12; ++k) measured[k] = s.joint_angle[legs_[k]];
    std::array<double, 2> arm_now{0.0, 0.0};
    for (std::size_t a = 0; a < 2; ++a)
      if (arms_[a] >= 0) arm_now[a] = s.joint_angle[static_cast<std::size_t>(arms_[a])];
    const Eigen::Matrix3d lean = Eigen::AngleAxisd(now.torso_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector2d error =
        walk::com_over_stance(geometry_, measured, arm_now, robot_.estimator().levelling(), now) -
        walk::com_over_stance(geometry_, now.joints, now.arms, lean, now);
    walk::apply_com_feedback(geometry_, gait_, error, cmd);
    if (com_error) *com_error = error;
  }
  walk::apply_attitude_feedback(gait_, walk::Attitude{s.pitch, s.roll, s.gyro.y(), s.gyro.x()}, cmd);
  return cmd;
}

std::array<double, 12> WalkDriver::send(const walk::WalkTargets& cmd, double t,
                                        const std::function<void(std::vector<proto::HingeCommand>&)>& tweak) {
  aim(cmd);
  auto hinges = control_.commands(targets_, robot_.state().joint_angle);
  if (tweak) tweak(hinges);
  robot_.step(hinges);
  if (trainer_) trainer_->drain();
  std::array<double, 12> clamped{};
  for (std::size_t k = 0; k < 12; ++k) clamped[k] = control_.clamp_target(legs_[k], targets_[legs_[k]]);
  in_flight_.emplace_back(t + gait_.lead, clamped);
  return clamped;
}

std::optional<std::array<double, 12>> WalkDriver::arriving(double t) {
  while (!in_flight_.empty() && in_flight_.front().first < t - 0.5 * kCycle) in_flight_.pop_front();
  if (!in_flight_.empty() && std::abs(in_flight_.front().first - t) <= 0.5 * kCycle) return in_flight_.front().second;
  return std::nullopt;
}

Placed place_robot(WalkDriver& driver, const WalkSetup& setup, double heading, double settle) {
  Placed placed;
  RobotLink& robot = driver.robot();
  TrainerLink* trainer = driver.trainer();
  JointController& control = driver.control();
  std::vector<double>& targets = driver.targets();

  // the server tells an agent its number a cycle or two after (init); the trainer's reset and
  // move address the robot by it, so wait for it (a walk right after connecting would
  // otherwise move nobody and start wherever the server dropped the robot)
  if (robot.requested_unum() == 0) {
    const std::vector<proto::HingeCommand> none;
    for (int c = 0; c < 25 && !robot.state().unum; ++c) robot.step(none);
    if (!robot.state().unum) {
      placed.error = "the server has not told this agent its uniform number after 25 cycles";
      return placed;
    }
  }
  const proto::Side side = robot.state().side.value_or(proto::Side::left);
  const int unum = robot.state().unum.value_or(robot.requested_unum());
  // the monitor's move and reset measure the yaw from +y; the walk's heading from +x
  const double monitor_yaw = heading - std::numbers::pi / 2;
  std::fill(targets.begin(), targets.end(), 0.0);
  const bool reset_first = trainer && trainer->supports_reset();
  if (reset_first) {
    proto::AgentCommand reset;
    reset.unum = unum;
    reset.team = side;
    reset.reset = proto::AgentReset{setup.start_x, setup.start_y, monitor_yaw};
    trainer->send({reset});
    // the reset reaches the world on another connection: hold every motor still until the
    // perception shows it (all joints at zero), so every walk starts from the same state
    const std::vector<proto::HingeCommand> still = control.commands(targets, targets);
    auto at_zero = [&] {
      for (double q : robot.state().joint_angle)
        if (std::abs(q) > 1e-3) return false;
      return true;
    };
    for (int c = 0; c < 50 && !at_zero(); ++c) robot.step(still);
    robot.step(still);
    control.reset();
    driver.blend_to_stand(setup.prepare);
  }
  if (trainer && (!reset_first || setup.move_start)) {
    // a real server has no reset: the robot is set down where it is moved to while its joints still
    // move (after a reset too with move_start: the start of a fresh robot on rcssserver3d, whatever
    // the walk before left behind)
    if (!reset_first) driver.blend_to_stand(setup.prepare);
    proto::AgentCommand move;
    move.unum = unum;
    move.team = side;
    move.move = proto::AgentMove{{setup.start_x, setup.start_y, driver.stand().torso.z() + 0.005}, monitor_yaw};
    trainer->send({move});
    driver.step();
  } else if (!trainer) {
    driver.blend_to_stand(setup.prepare);
    driver.step({proto::BeamCommand{setup.start_x, setup.start_y, heading}});
  }

  // settle, then take the start from fresh ground truth (and the attitude of the still robot)
  const double placed_at = robot.state().time;
  driver.hold_stand(settle);
  for (int c = 0; c < 6 && robot.state().ground_truth_time <= placed_at + kCycle; ++c) driver.hold_stand(kCycle);
  robot.estimator().level_from_accelerometer();
  const auto start = robot.estimator().torso_xy();
  if (!start) {
    placed.error = "the server sends no ground truth (mypos): start gaitswarm-sim with --sense-mypos";
    return placed;
  }
  placed.start = *start;
  return placed;
}

}  // namespace gs::agent::runtime
