// Steering of the walk-to-target behaviour (paper §4.3, Table 3): from the robot's pose and a
// target point on the ground, the step request of the omnidirectional walk (forward, lateral,
// turn per step, within the gait's Ds, D_lat and S_theta). Pure functions, no I/O.
//
// The rule, per step (e = the target's bearing minus the heading, wrapped to (-pi, pi], d = the
// distance to the target):
//   arrived     d <= arrive_radius: the zero request (the walk closes)
//   far         (d >= lateral_range) turn clamp(turn_gain * e, -S_theta, S_theta),
//               forward D * max(min_forward, cos e), lateral 0
//   close       (d < lateral_range) no turn; forward clamp(d cos e, 0, D), lateral
//               clamp(d sin e, -D_lat, D_lat): the target's own offset in the body frame, within
//               the gait's limits; when the target lies behind (cos e < 0) it is `passed`: the
//               walk should close (the steps already committed carry the robot to it)
// where D = Ds, or within R = slow_time * Ds / (Ts + Td) of the target Ds * max(slow_min, d / R):
// the walk slows down over its last slow_time s before it stops.
//
// NOTE: the walk engine keeps the steps it has already committed (set_request's change_delay),
// so a request takes effect a step or two later. Steering from the measured pose alone would
// turn again for a turn already under way and overshoot; the caller steers from the pose the
// robot will have when the committed steps are done (predict_pose), as the plan says.
#pragma once

#include <Eigen/Core>

#include "agent/walk/footsteps.hpp"
#include "agent/walk/gait_params.hpp"
#include "agent/walk/types.hpp"

namespace gs::agent::runtime {

/// How the walk steers to its target.
struct SteerOptions {
  double arrive_radius = 0.2;  ///< the target is reached within this distance, m
  /// Fraction of the heading error turned per step (0, 1]. NOTE: 0.5 (turning at S_theta = 15
  /// deg per step from a stand for any error above 30 deg) threw the shipped fast gait
  /// (forward_fast_robust.json) at 85 and 90 deg of Table 3's turning test, 2.4-3.3 s into the
  /// walk; at 0.15 it reached all 16 start angles tried (28-180 deg, either side) at 0.83-0.94
  /// m/s, at 0.12 all 16 at 0.81-0.93 (docs/omni-walk.md).
  double turn_gain = 0.15;
  double min_forward = 0.3;    ///< forward step while turning, as a fraction of Ds [0, 1]
  double lateral_range = 0.5;  ///< closer than this, step onto the target without turning, m (>= 0)
  /// The walk slows down over the last slow_time s at full speed: closer than the distance the gait
  /// walks in that time, R = slow_time * Ds / (Ts + Td), the forward step shrinks to Ds * max(slow_min,
  /// d / R), so that it closes from a slow step, s (0: never). NOTE: without it the shipped fast
  /// gait reached all 25 seeded turning-test walks and then fell in 6 of them in the closing step,
  /// 0.5-0.9 s after arriving at 0.9 m/s; with R = 0.6 m (0.7 s) none fell and each arrived 0.1-0.2
  /// s later; R = 1.0 m slowed it so early that 6 of 25 did not arrive in 40 s. A fixed 0.6 m
  /// made the slow default gait (0.33 m/s) creep and close short of a target 1 m ahead 7 times in
  /// 20 s; 0.7 s is 0.23 m for it (docs/omni-walk.md).
  double slow_time = 0.7;
  double slow_min = 0.3;       ///< the smallest forward step of the slow-down, fraction of Ds [0, 1]

  /// Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

/// What one steering decision says.
struct SteerCommand {
  walk::StepRequest request;  ///< the step to walk (zero when arrived)
  bool arrived = false;       ///< the pose is within arrive_radius of the target
  bool passed = false;        ///< closer than lateral_range with the target behind: close the walk
  double distance = 0.0;      ///< from the pose to the target, m
  double bearing_error = 0.0; ///< the target's bearing minus the heading, rad in (-pi, pi]
};

/// The step request that walks a robot at `pose` (world frame: x, y in m, heading theta in rad)
/// to `target` (world x, y, m), within the limits of `gait` (Ds, D_lat, S_theta). Throws
/// std::invalid_argument for bad options or a pose or target that is not finite.
[[nodiscard]] SteerCommand steer(const walk::Pose2& pose, const Eigen::Vector2d& target, const walk::GaitParams& gait,
                                 const SteerOptions& options = SteerOptions{});

/// The pose the robot will have once the steps already planned are walked: the measured pose
/// moved by the plan's own motion from `plan_now` to `plan_later` (both in the plan's frame),
/// i.e. measured ⊕ (plan_now⁻¹ ⊕ plan_later). Drift between plan and world does not matter:
/// only the plan's relative motion is applied to the measured pose.
[[nodiscard]] walk::Pose2 predict_pose(const walk::Pose2& measured, const walk::Pose2& plan_now,
                                       const walk::Pose2& plan_later);

/// The body's pose (the midpoint of the feet and their mean heading) after step `index` of
/// `plan` has landed: the support foot and the swing foot's landing pose. Throws
/// std::out_of_range for an index beyond the plan.
[[nodiscard]] walk::Pose2 body_after_step(const walk::FootstepPlan& plan, std::size_t index);

}  // namespace gs::agent::runtime
