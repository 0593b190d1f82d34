// The fitness of a walk trial, paper Eq. 19-23:
//   f_dis   = |phi_end - phi_start|                                   (19) distance walked, m
//   f_zmp   = sum_k sqrt((p^x_k - p_x,k)^2 + (p^y_k - p_y,k)^2)       (20) measured vs expected ZMP, m
//   x_f     = c_x - (x_footR + x_footL)/2                              (21) at each double-support start
//   f_shake = sum over double supports of (|x_f| < th ? 0 : c)        (22)
//   F       = gamma1 f_dis - gamma2 f_zmp - gamma3 f_shake - f_falling (23)
// NOTE: Eq. 22 states the penalty for one double support; over a trial we add it up for every
// double-support start, so a gait that shakes at every step scores worse than one that shakes once.
// Beyond the paper, two optional penalties (0 by default, so F is Eq. 23): a gait whose plan the
// robot cannot follow — a vertical CoM trajectory with g + cdd_z <= 0 (walk_engine.hpp), or planned
// leg joint rates above overspeed_limit times the motors' max speed — loses infeasible_penalty,
// resp. overspeed_penalty per unit of (peak rate / max speed - overspeed_limit), so that an
// optimizer cannot score with a plan that only the simulator's clamps turn into a walk:
//   F = gamma1 f_dis - gamma2 f_zmp - gamma3 f_shake - f_falling - f_infeasible - f_overspeed - f_model
// and (issue 20) f_model for a plan outside the walk's own model: limit_penalty per unit of the
// fraction of walk cycles whose planned leg targets are out of reach or out of the joint limits,
// plus zmp_miss_penalty per metre by which the solved CoM's ZMP misses its reference (at worst)
// beyond zmp_miss_allowed.
// NOTE: Eq. 19 is the distance of the end point from the start in the plane (x, y); the optional
// `direction` of FitnessOptions projects it onto the commanded direction instead (so walking
// backwards or sideways does not count as progress for a forward walk).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace gs::agent::runtime {

/// Weights and penalties of Eq. 22-23. The defaults are ours (the paper gives none); they make
/// one metre of walking worth as much as 1 cm of mean ZMP error over a 10 s walk at 50 Hz.
struct FitnessOptions {
  double gamma1 = 1.0;            ///< per m of f_dis
  double gamma2 = 0.02;           ///< per m of summed ZMP error (500 samples over 10 s)
  double gamma3 = 0.05;           ///< per unit of f_shake
  double shake_threshold = 0.03;  ///< th_theta of Eq. 22, m
  double shake_penalty = 1.0;     ///< c of Eq. 22
  double fall_penalty = 5.0;      ///< f_falling of Eq. 23 when the robot fell
  double infeasible_penalty = 0.0;  ///< f_infeasible when the vertical CoM plan is infeasible
  double overspeed_penalty = 0.0;   ///< f_overspeed per unit of planned peak rate / max speed above the limit
  double overspeed_limit = 1.2;     ///< planned peak joint rate / max speed allowed without penalty
  double limit_penalty = 0.0;       ///< per unit of the fraction of cycles with leg targets out of reach or limits
  double zmp_miss_penalty = 0.0;    ///< per m of the plan's worst ZMP miss beyond zmp_miss_allowed
  double zmp_miss_allowed = 0.01;   ///< m
  /// When set (a unit vector in the ground plane), f_dis is the signed progress along it
  /// instead of the plain distance of Eq. 19.
  std::optional<Eigen::Vector2d> direction;

  /// Throws std::invalid_argument naming the field when a value is negative or not finite.
  void validate() const;
};

/// What a trial recorded, in the world frame, SI units.
struct TrialRecord {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  ///< torso (x, y) when the walk began
  Eigen::Vector2d end = Eigen::Vector2d::Zero();    ///< torso (x, y) when it ended
  std::vector<Eigen::Vector2d> zmp_expected;        ///< per cycle: planned ZMP
  std::vector<Eigen::Vector2d> zmp_measured;        ///< per cycle: ZMP from the foot sensors
  std::vector<double> shake_xf;                     ///< x_f of Eq. 21 at each double-support start, m
  bool fell = false;
  bool feasible = true;       ///< the vertical CoM plan keeps g + cdd_z > 0
  double plan_speed = 0.0;    ///< largest planned leg joint rate over the walk / that joint's max speed
  double plan_outside = 0.0;  ///< fraction of walk cycles whose planned leg targets are out of reach or limits
  double plan_zmp_miss = 0.0; ///< largest |ZMP of the solved CoM - ZMP reference| over the walk, m
};

/// The terms of Eq. 19-23 and F.
struct FitnessTerms {
  double f_dis = 0.0;
  double f_zmp = 0.0;
  double f_shake = 0.0;
  double f_falling = 0.0;
  double f_infeasible = 0.0;
  double f_overspeed = 0.0;
  double f_model = 0.0;
  double F = 0.0;
};

/// Scores a trial. Throws std::invalid_argument when the expected and measured ZMP series
/// differ in length (they must be sampled on the same cycles).
[[nodiscard]] FitnessTerms score(const TrialRecord& record, const FitnessOptions& options);

/// How a walk to one target point went (paper §4.3: the omnidirectional walk is trained on
/// walks to target points; goto_walk.hpp walks them).
struct TargetWalk {
  double start_distance = 0.0;  ///< from the start to the target, m
  double end_distance = 0.0;    ///< from where the walk ended to the target, m
  bool reached = false;
  double time = 0.0;            ///< to arrival when reached, s
  bool fell = false;
};

/// The score of a walk to a target point, in m/s, maximised: when reached, the distance over
/// the time it took (the speed of the paper's Table 3); when not, the distance made good over the
/// whole time allowed, `max_time` (so the two meet at an arrival just in time); less
/// `fall_penalty` after a fall (Eq. 23's f_falling). Throws std::invalid_argument when max_time
/// is not positive or a reached walk has no time.
[[nodiscard]] double target_score(const TargetWalk& walk, double max_time, double fall_penalty);

}  // namespace gs::agent::runtime
