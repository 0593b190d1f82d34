// The swing foot trajectory (paper Figs. 6-7): the sole stays parallel to the ground, lifts off
// and lands with zero vertical velocity, and reaches the height Hsw at mid-swing.
#pragma once

#include <Eigen/Core>

#include "agent/walk/types.hpp"

namespace gs::walk {

/// The swing foot's pose and velocity at one instant (world frame, m, m/s).
struct SwingState {
  FootPose pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

/// The swing foot moving from `from` to `to` (sole centres on the ground) during a single
/// support phase of `period` s, at time tau in [0, period] since lift-off (clamped).
///
/// Height: z(s) = 16 Hsw s^2 (1 - s)^2 with s = tau / period, so z = dz/dt = 0 at both ends
/// and z = Hsw at s = 1/2. Horizontal position and yaw: quintic smoothstep
/// 10 s^3 - 15 s^4 + 6 s^5 (zero velocity and acceleration at both ends), yaw the short way round.
[[nodiscard]] SwingState swing_foot(const Pose2& from, const Pose2& to, double height, double period, double tau);

}  // namespace gs::walk
