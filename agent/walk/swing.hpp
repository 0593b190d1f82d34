// The swing foot trajectory (paper Figs. 6-7): the sole stays parallel to the ground, lifts off
// and lands with zero vertical velocity, and reaches the height Hsw at mid-swing.
#pragma once

#include <Eigen/Core>

#include "agent/walk/types.hpp"

namespace gs::agent::walk {

/// The swing foot's pose and velocity at one instant (world frame, m, m/s).
struct SwingState {
  FootPose pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

/// The swing foot moving from `from` to `to` (sole centres on the ground) during a single
/// support phase of `period` s, at time tau in [0, period] since lift-off (clamped).
///
/// Height: z(s) = 16 Hsw s^2 (1 - s)^2 with s = tau / period, so z = dz/dt = 0 at both ends
/// and z = Hsw at s = 1/2. Horizontal position and yaw, as a share w(s) of the way: with
/// ramp = 0 the quintic smoothstep 10 s^3 - 15 s^4 + 6 s^5 (zero velocity and acceleration at
/// both ends; peak speed 1.875 times the mean); with ramp in (0, 0.5] a speed that rises as a
/// half cosine over the first `ramp` share of the swing, stays constant and falls the same way
/// over the last share (zero velocity at both ends; peak speed 1 / (1 - ramp) times the mean, so
/// the leg joints need less speed for the same step). Yaw goes the short way round.
[[nodiscard]] SwingState swing_foot(const Pose2& from, const Pose2& to, double height, double period, double tau,
                                    double ramp = 0.0);

/// The share of the way w(s) of `swing_foot` and its derivative dw/ds, for s in [0, 1] (clamped).
struct SwingShare {
  double w = 0.0;
  double dw = 0.0;
};
[[nodiscard]] SwingShare swing_share(double s, double ramp);

}  // namespace gs::agent::walk
