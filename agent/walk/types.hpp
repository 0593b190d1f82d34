// Small value types shared by the walk engine: ground-plane poses and foot sides.
//
// Frames: the walk's world frame has x forward (the robot's heading when the plan starts),
// y to the robot's left and z up, with the origin on the ground midway between the feet of the
// starting stand. Units are SI (m, rad, s).
#pragma once

#include <cmath>
#include <numbers>

namespace gs::agent::walk {

/// Which foot: the left or the right one.
enum class Side { left, right };

/// +1 for the left foot, -1 for the right foot (the sign of its lateral offset).
[[nodiscard]] constexpr double side_sign(Side s) { return s == Side::left ? 1.0 : -1.0; }

/// The other foot.
[[nodiscard]] constexpr Side other(Side s) { return s == Side::left ? Side::right : Side::left; }

/// Wraps an angle to (-pi, pi].
[[nodiscard]] inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

/// A pose on the ground plane: position (x, y) in m and heading theta in rad about +z.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  /// The pose reached by moving (dx, dy) in this pose's frame and turning by dtheta.
  [[nodiscard]] Pose2 moved(double dx, double dy, double dtheta = 0.0) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * dx - s * dy, y + s * dx + c * dy, wrap_angle(theta + dtheta)};
  }
};

/// A foot's pose in the world frame: the centre of its sole (x, y, z in m; z = 0 on the
/// ground) and its heading yaw in rad. The sole stays parallel to the ground throughout.
struct FootPose {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;
};

}  // namespace gs::agent::walk
