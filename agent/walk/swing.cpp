#include "agent/walk/swing.hpp"

#include <algorithm>

namespace gs::walk {

SwingState swing_foot(const Pose2& from, const Pose2& to, double height, double period, double tau) {
  const double s = std::clamp(tau / period, 0.0, 1.0);
  const double u = 1.0 - s;

  // vertical: quartic bump
  const double z = 16.0 * height * s * s * u * u;
  const double dz = 16.0 * height * 2.0 * s * u * (u - s) / period;

  // horizontal and yaw: quintic smoothstep
  const double w = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
  const double dw = 30.0 * s * s * u * u / period;
  const double dyaw = wrap_angle(to.theta - from.theta);

  SwingState out;
  out.pose = {from.x + w * (to.x - from.x), from.y + w * (to.y - from.y), z, wrap_angle(from.theta + w * dyaw)};
  out.velocity = {dw * (to.x - from.x), dw * (to.y - from.y), dz};
  return out;
}

}  // namespace gs::walk
