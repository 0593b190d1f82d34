// The walk driver that every walk of the agent is made of (trial.hpp, goto_walk.hpp, stand):
//
//  - WalkSetup: where the robot starts, how long it settles, how its joints are driven and the
//    walk's start timing: the part that a walk trial and a walk to a target share.
//  - WalkDriver: the joint side of a walk, stepped once per cycle: the joint controller, the
//    targets it drives to (the 12 leg joints and the 2 shoulder pitches from the walk, every
//    other joint held at 0), the command lead (the plan one GaitParams::lead ahead, with the
//    gait's sensor feedback) and the commands in flight (sent for a time still to come).
//  - place_robot: the placement (the uniform number, the trainer's reset or move, or the
//    agent's own beam), the settle, fresh ground truth and the attitude levelled.
//
// The driver is written against RobotLink and TrainerLink (robot_link.hpp), so that the
// placement and the command flow are tested with a scripted robot, without a server.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "agent/runtime/joint_control.hpp"
#include "agent/runtime/robot_link.hpp"
#include "agent/walk/gait_params.hpp"
#include "agent/walk/leg_kinematics.hpp"
#include "agent/walk/walk_engine.hpp"

namespace gs::agent::runtime {

/// The server's cycle, s.
inline constexpr double kCycle = 0.02;

/// Seeded perturbations of a walk (a trial, or a walk to a target: the start heading, the extra
/// standing and the GYR noise; the jolt and the clock step are a trial's), so that a gait is not
/// scored on one exact start alone. With seed 0 or all amplitudes 0 the walk is the plain one. The same seed gives the same draws.
/// NOTE: neither rcssserver3d's trainer nor ours can push a robot (`move` and `pos` set every
/// body's velocity to zero, and the one ball is shared by all robots of a run); the `jolt`
/// disturbs the robot from inside instead: a seeded pulse on both hip pitch and roll targets.
struct Perturbation {
  std::uint64_t seed = 0;     ///< 0: no perturbation
  double heading = 0.0;       ///< start heading drawn uniformly in +-heading, rad
  double delay = 0.0;         ///< extra standing before the walk drawn uniformly in [0, delay], s
  double jolt = 0.0;          ///< amplitude of the hip pulse, rad (signs drawn), 0: none
  double jolt_length = 0.1;   ///< how long the pulse lasts, s
  /// Noise on the GYR the agent reads, uniform in +-this on each axis every walk cycle, rad/s:
  /// one unit of the perceptor's last printed digit (0.01 deg/s) is what the real server's float
  /// arithmetic changes, and the fast gait of issue 12 grew one such unit into another walk.
  double gyro_jitter = 0.0;
  /// One jump of the walk's clock by this (sign drawn) at a drawn time, s, 0: none: what an odd
  /// step of rcssserver3d's clock did to a walk timed by it, and a phase error of that size.
  double clock_step = 0.0;
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// The seeded draws of one walk's perturbation: the same seed gives the same draws.
struct PerturbDraws {
  double heading = 0.0;           ///< added to the start heading, rad
  double delay = 0.0;             ///< added to the settle, s
  double jolt_start = -1.0;       ///< walk time of the hip pulse, s (-1: none)
  double jolt_pitch = 0.0;        ///< rad
  double jolt_roll = 0.0;         ///< rad
  double clock_at = -1.0;         ///< walk time of the clock step, s (-1: none)
  double clock_step = 0.0;        ///< s
  std::uint64_t jitter_seed = 0;  ///< the GYR noise's own stream
};

/// The draws of `p` for a walk of `duration` s (the jolt and the clock step fall in it).
[[nodiscard]] PerturbDraws draw_perturbation(const Perturbation& p, double duration);

/// The GYR noise of a perturbation: uniform in +-gyro_jitter on each axis, one draw per walk cycle
/// from the draws' own stream (trials and walks to a target add it alike).
class GyroJitter {
 public:
  GyroJitter(const Perturbation& p, const PerturbDraws& draws) : amplitude_(p.gyro_jitter), rng_(draws.jitter_seed) {}
  [[nodiscard]] bool active() const { return amplitude_ > 0.0; }
  /// This cycle's noise, rad/s (zero, and nothing drawn, when off).
  [[nodiscard]] Eigen::Vector3d next() {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    if (active())
      for (int k = 0; k < 3; ++k) v[k] = amplitude_ * unit_(rng_);
    return v;
  }

 private:
  double amplitude_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{-1.0, 1.0};
};

/// Where a walk starts and how its joints are driven: shared by TrialOptions and GotoOptions.
struct WalkSetup {
  double start_x = -10.0;      ///< start pose on the field, world frame, m
  double start_y = 0.0;
  double start_heading = 0.0;  ///< rad; 0 faces +x (the opponent's goal)
  double settle = 2.0;         ///< standing still at the start pose before walking, s
  double prepare = 0.6;        ///< driving the joints to the standing pose before placing, s
  /// Where the server offers a reset (gaitswarm-sim), follow it with the trainer's `move`: the start
  /// a real rcssserver3d gives a fresh robot (it has no reset): set down just above its standing
  /// height at the end of `prepare`, while its joints still move, and left to settle. The reset
  /// alone puts it down standing still, a calmer start than any real server's.
  bool move_start = false;
  JointControlOptions control; ///< gains; `kp` and `predict` are taken from the gait (unless kp is set below)
  /// When set, these replace the gait's own start_hold, start_shift, ramp_steps and kp.
  std::optional<double> start_hold, start_shift, ramp_steps, kp;
  walk::WalkOptions walk;

  /// Throws std::invalid_argument naming the field (as "`what` option NAME") when a value is out of range.
  void validate(const std::string& what) const;
  /// How a walk with `gait` drives the joints (walk_control with this setup's kp).
  [[nodiscard]] JointControlOptions control_for(const walk::GaitParams& gait) const;
  /// The walk's options with `gait`'s start timing and this setup's overrides (walk_timing).
  [[nodiscard]] walk::WalkOptions timing_for(const walk::GaitParams& gait) const;
};

/// Maps the walk's 12 leg joints (walk::leg_joint_names) to `type`'s joint indices. Throws
/// std::runtime_error naming a joint the type lacks.
[[nodiscard]] std::array<std::size_t, 12> leg_indices(const model::RobotType& type);

/// The shoulder pitch joints (laj1, raj1) of `type`, or -1 where it has none.
[[nodiscard]] std::array<int, 2> arm_indices(const model::RobotType& type);

/// How a walk with `gait` drives the joints: `base` with the gait's gain (or `kp` when set) and
/// its prediction weight. Every walk (trial, walk to a target) uses it, so a gait walks alike in both.
[[nodiscard]] JointControlOptions walk_control(const JointControlOptions& base, const walk::GaitParams& gait,
                                               std::optional<double> kp = std::nullopt);

/// `base` with the gait's start timing (start_hold, start_shift, ramp_steps), each replaced by
/// the override when given.
[[nodiscard]] walk::WalkOptions walk_timing(const walk::WalkOptions& base, const walk::GaitParams& gait,
                                            std::optional<double> start_hold = std::nullopt,
                                            std::optional<double> start_shift = std::nullopt,
                                            std::optional<double> ramp_steps = std::nullopt);

/// The leg angles a robot measures and the sole frames they give (torso frame).
struct MeasuredLegs {
  walk::LegAngles left{}, right{};
  Eigen::Isometry3d left_sole, right_sole;
};

/// The measured legs of state `s` (joint indices `legs`), through the leg forward kinematics.
[[nodiscard]] MeasuredLegs measure_legs(const walk::LegGeometry& geometry, const std::array<std::size_t, 12>& legs,
                                        const RobotState& s);

/// x_f of Eq. 21: the measured whole-body CoM ahead of the feet centre, in the levelled torso frame, m.
[[nodiscard]] double measured_xf(const walk::LegGeometry& geometry, const MeasuredLegs& legs,
                                 const Eigen::Matrix3d& level);

/// The joint side of a walk on one robot (see the file comment). Throws std::invalid_argument
/// when the engine rejects `gait` (its standing pose cannot be built), std::runtime_error when
/// the robot type lacks a walk joint.
class WalkDriver {
 public:
  WalkDriver(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait, const WalkSetup& setup);

  [[nodiscard]] RobotLink& robot() { return robot_; }
  [[nodiscard]] TrainerLink* trainer() { return trainer_; }
  [[nodiscard]] const walk::GaitParams& gait() const { return gait_; }
  [[nodiscard]] const walk::LegGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const std::array<std::size_t, 12>& legs() const { return legs_; }
  [[nodiscard]] const std::array<int, 2>& arms() const { return arms_; }
  [[nodiscard]] const walk::WalkOptions& timing() const { return timing_; }
  /// The gait's standing pose (where every walk starts and ends).
  [[nodiscard]] const walk::WalkTargets& stand() const { return stand_; }
  [[nodiscard]] JointController& control() { return control_; }
  /// The joint targets of every joint of the robot type, rad.
  [[nodiscard]] std::vector<double>& targets() { return targets_; }

  /// The walk's 12 leg joints and 2 shoulder pitches of `tg` become the targets.
  void aim(const walk::WalkTargets& tg);
  /// One cycle: the controller's commands for the targets (and `extra` before them), the trainer drained.
  void step(const std::vector<proto::Command>& extra = {});
  /// Holds the standing pose for `seconds` (rounded to cycles).
  void hold_stand(double seconds);
  /// From wherever the joints are to the standing pose in `seconds`, every joint arriving at the
  /// same time (a smoothstep), so that the body stays balanced on the way.
  void blend_to_stand(double seconds);

  /// The targets a walk sends at walk time `t`: the plan one command latency ahead with the
  /// gait's sensor feedback (walk_command). `com_error` (when set) receives the CoM's error.
  [[nodiscard]] walk::WalkTargets command(walk::WalkEngine& engine, const walk::WalkTargets& now, double t,
                                          Eigen::Vector2d* com_error = nullptr) const;
  /// Sends `cmd` as this cycle's walk command at walk time `t` (after `tweak` has seen the hinge
  /// commands, when set) and keeps its clamped leg targets in flight for t + lead. Returns them.
  std::array<double, 12> send(const walk::WalkTargets& cmd, double t,
                              const std::function<void(std::vector<proto::HingeCommand>&)>& tweak = {});
  /// The leg targets sent for walk time `t` (within half a cycle), dropping those meant for earlier.
  [[nodiscard]] std::optional<std::array<double, 12>> arriving(double t);

 private:
  RobotLink& robot_;
  TrainerLink* trainer_;
  walk::GaitParams gait_;
  walk::LegGeometry geometry_;
  std::array<std::size_t, 12> legs_;
  std::array<int, 2> arms_;
  walk::WalkOptions timing_;
  walk::WalkTargets stand_;
  JointController control_;
  std::vector<double> targets_;
  std::deque<std::pair<double, std::array<double, 12>>> in_flight_;  // (walk time meant for, clamped targets)
};

/// Where place_robot put the robot.
struct Placed {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  ///< ground-truth torso (x, y) after the settle, m
  std::string error;  ///< non-empty when the robot could not be placed (no number, no ground truth)
};

/// Places the robot at (setup.start_x, setup.start_y) facing `heading`, upright: the trainer's
/// reset where the server offers it (every joint at zero, as after creation), else the joints to
/// the standing pose first and then the trainer's move (any rcssserver3d) or the agent's own beam
/// (before kick-off only). Waits first for the server to tell the agent its number (the trainer
/// addresses the robot by it). Then holds the standing pose for `settle` s, waits for fresh
/// ground truth and levels the attitude from the accelerometer of the still robot.
[[nodiscard]] Placed place_robot(WalkDriver& driver, const WalkSetup& setup, double heading, double settle);

}  // namespace gs::agent::runtime
