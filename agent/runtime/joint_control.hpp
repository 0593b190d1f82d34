// Joint control through hinge effectors: the walk's joint targets become target velocities
// (the only thing an rcssserver3d hinge effector takes), by a proportional law on the angle
// error with an optional feed-forward of the target's own rate:
//   v = ff * (q_target(t) - q_target(t - dt)) / dt + kp * (q_target - q_measured),
// clamped to the joint's max speed, with the target kept inside the joint's limits by a margin.
// NOTE: the server applies a command one cycle late (a reply to perception k shows in k + 2),
// so the walk trial asks the walk engine for the targets one cycle ahead of the perception.
#pragma once

#include <string>
#include <vector>

#include "common/robot_model.hpp"
#include "proto/agent_messages.hpp"

namespace gs::agent {

/// Gains and margins of the joint controller.
struct JointControlOptions {
  double kp = 20.0;            ///< 1/s: velocity per rad of error (20 walks the default gait steadily)
  double feed_forward = 1.0;   ///< weight of the target rate (0 off, 1 full)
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

  /// Forgets the previous target (call between trials).
  void reset() { previous_.clear(); }

  /// A target clamped into joint `i`'s limits less the margin, rad.
  [[nodiscard]] double clamp_target(std::size_t i, double target) const;

 private:
  const model::RobotType& type_;
  JointControlOptions options_;
  std::vector<double> previous_;
};

}  // namespace gs::agent
