// Joint control through hinge effectors: the walk's joint targets become target velocities
// (the only thing an rcssserver3d hinge effector takes), by a proportional law on the angle
// error with a feed-forward of the target's own rate and a prediction of the command in flight:
//   r_k   = the target sent with reply k (kept inside the joint's limits by a margin)
//   q^    = q_k + p dt v_{k-1}                   (where the joint is when v_k starts to act)
//   v_k   = ff (r_k - r_{k-1}) / dt + kp ((r_k - p (r_k - r_{k-1})) - q^),
// clamped to the joint's max speed. v_{k-1} is the (clamped) command sent with the previous reply.
// NOTE: the server applies a command one cycle late (a reply to perception k shows in k + 2):
// v_{k-1} moves the joint between perceptions k and k + 1, v_k between k + 1 and k + 2. With the
// target taken two cycles ahead (r_k = target at t_k + 2 dt), p = 1, ff = 1 and kp = 1/dt the
// law is dead-beat on that plant: q_{k+2} = r_k exactly. p = 0 is the plain law
// v = ff rate + kp (r_k - q_k) (the walk took its targets one cycle ahead with it); the walk's
// gait parameters `lead` and `predict` choose the lead and p.
#pragma once

#include <string>
#include <vector>

#include "common/robot_model.hpp"
#include "proto/agent_messages.hpp"

namespace gs::agent::runtime {

/// Gains and margins of the joint controller.
struct JointControlOptions {
  double kp = 20.0;            ///< 1/s: velocity per rad of error (20 walks the default gait steadily)
  double feed_forward = 1.0;   ///< weight of the target rate (0 off, 1 full)
  double predict = 0.0;        ///< p: weight of the command in flight in the prediction (0 off, 1 full)
  double limit_margin = 0.02;  ///< targets are kept this far inside the limits, rad
  double cycle = 0.02;         ///< the server cycle, s

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// Turns joint targets into hinge velocity commands for one robot type.
class JointController {
 public:
  /// @param type the robot type (joint order, limits and max speeds).
  JointController(const model::RobotType& type, const JointControlOptions& options);

  /// The velocity command of every joint. `targets` and `measured` are indexed like the type's
  /// joints (rad). The first call after reset() has no previous target and uses no feed-forward.
  [[nodiscard]] std::vector<proto::HingeCommand> commands(const std::vector<double>& targets,
                                                          const std::vector<double>& measured);

  /// Forgets the previous target and command (call between trials).
  void reset() {
    previous_.clear();
    sent_.clear();
  }

  /// A target clamped into joint `i`'s limits less the margin, rad.
  [[nodiscard]] double clamp_target(std::size_t i, double target) const;

  /// Per joint, whether the last call's command hit the max speed.
  [[nodiscard]] const std::vector<bool>& saturated() const { return saturated_; }
  /// Per joint, whether the last call's target lay outside the limits less the margin.
  [[nodiscard]] const std::vector<bool>& clamped() const { return clamped_; }
  /// The options in use.
  [[nodiscard]] const JointControlOptions& options() const { return options_; }
  /// Changes the prediction weight p (0-1) for the next commands; throws std::invalid_argument outside.
  void set_predict(double predict);

 private:
  const model::RobotType& type_;
  JointControlOptions options_;
  std::vector<double> previous_;  // r_{k-1}
  std::vector<double> sent_;      // v_{k-1}
  std::vector<bool> saturated_, clamped_;
};

}  // namespace gs::agent::runtime
