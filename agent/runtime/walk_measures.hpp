// The measurements of a walk, each an observer of the walk's cycles (the walk driver steps the
// robot; these only look): the measured and expected ZMP of Eq. 20, x_f of Eq. 21 at each
// double-support start, the plan's joint rate against the motors, and the plan against its own
// model before the walk. A walk trial (trial.cpp) feeds them one WalkCycle per cycle.
//
// Measured ZMP: the FRP centres of both feet, mapped into the torso frame by the leg forward
// kinematics of the measured joint angles, weighted by their vertical forces; the expected ZMP
// is the walk's reference mapped into the same frame through the planned torso pose. Both are
// levelled by the torso tilt estimated from the accelerometer.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "agent/runtime/robot_state.hpp"
#include "agent/runtime/walk_driver.hpp"
#include "agent/walk/walk_engine.hpp"
#include "common/robot_model.hpp"

namespace gs::agent::runtime {

/// What one cycle of a walk shows its observers.
struct WalkCycle {
  double t = 0.0;                    ///< walk time, s
  const RobotState& state;           ///< the robot's latest state
  const walk::WalkTargets& plan;     ///< the plan at t (no feedback)
  const MeasuredLegs& legs;          ///< the measured legs
  const Eigen::Matrix3d& level;      ///< the torso's levelling rotation (StateEstimator::levelling)
};

/// The plan's worst leg joint rate over the motors' speed limit.
class PlanRate {
 public:
  PlanRate(const model::RobotType& type, const std::array<std::size_t, 12>& legs);
  void observe(const WalkCycle& c);
  [[nodiscard]] double worst() const { return worst_; }

 private:
  std::array<double, 12> max_speed_{};
  std::array<double, 12> q_{};
  double t_ = 0.0, worst_ = 0.0;
  bool have_ = false;
};

/// The measured and expected ZMP in the levelled torso frame (Eq. 20's series).
class ZmpMeasure {
 public:
  ZmpMeasure(const model::RobotType& type, const walk::LegGeometry& geometry);
  struct Sample {
    std::optional<Eigen::Vector2d> measured;  ///< none when no foot carries weight
    Eigen::Vector2d expected = Eigen::Vector2d::Zero();
  };
  /// The cycle's pair, `expected_world` the plan's expected ZMP (world frame); kept when measured.
  Sample observe(const WalkCycle& c, const Eigen::Vector2d& expected_world);
  [[nodiscard]] const std::vector<Eigen::Vector2d>& measured() const { return measured_; }
  [[nodiscard]] const std::vector<Eigen::Vector2d>& expected() const { return expected_; }

 private:
  Eigen::Vector3d left_offset_, right_offset_;  // foot-body centre relative to the sole centre, torso axes
  Eigen::Matrix3d model_to_torso_;              // model: x right, y forward, z up; torso: x forward, y left
  std::vector<Eigen::Vector2d> measured_, expected_;
};

/// x_f of Eq. 21 at each double-support start of the plan.
class ShakeMeasure {
 public:
  ShakeMeasure(const walk::LegGeometry& geometry, std::vector<double> double_support_starts);
  void observe(const WalkCycle& c);
  [[nodiscard]] const std::vector<double>& x_f() const { return x_f_; }

 private:
  const walk::LegGeometry& geometry_;
  std::vector<double> starts_;
  std::size_t next_ = 0;
  std::vector<double> x_f_;
};

/// The plan against its own model over [kCycle, duration) (no feedback): the fraction of cycles
/// whose leg targets are out of reach or limits, and the worst |ZMP of the solved CoM - reference|.
/// NOTE: from the first cycle after 0: the ZMP of the plan's first grid sample takes the start's
/// velocity for an acceleration (Eq. 6 at the boundary).
struct PlanCheck {
  double outside = 0.0;   ///< fraction of cycles
  double zmp_miss = 0.0;  ///< m
};
[[nodiscard]] PlanCheck check_plan(walk::WalkEngine& engine, double duration);

/// A world-frame point of the plan seen from the planned torso (its heading along x).
[[nodiscard]] Eigen::Vector2d plan_to_torso(const walk::WalkTargets& tg, const Eigen::Vector2d& p);

}  // namespace gs::agent::runtime
