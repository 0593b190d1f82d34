// Steering of the walk-to-target behaviour (paper §4.3, Table 3): from the robot's pose and a
// target point on the ground, the step request of the omnidirectional walk (forward, lateral,
// turn per step, within the gait's Ds, D_lat and S_theta). Pure functions, no I/O.
//
// The rule, per step (e = the target's bearing minus the heading, wrapped to (-pi, pi], d = the
// distance to the target):
//   arrived     d <= arrive_radius: the zero request (the walk closes)
//   far         (d >= lateral_range) turn clamp(turn_gain * e, -S_theta, S_theta),
//               forward Ds * max(min_forward, cos e), lateral 0
//   close       (d < lateral_range) no turn; forward clamp(d cos e, 0, Ds), lateral
//               clamp(d sin e, -D_lat, D_lat): the target's own offset in the body frame, within
//               the gait's limits; when the target lies behind (cos e < 0) it is `passed`: the
//               walk should close (the steps already committed carry the robot to it)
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
  double turn_gain = 0.5;      ///< fraction of the heading error turned per step (0, 1]
  double min_forward = 0.3;    ///< forward step while turning, as a fraction of Ds [0, 1]
  double lateral_range = 0.5;  ///< closer than this, step onto the target without turning, m (>= 0)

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
