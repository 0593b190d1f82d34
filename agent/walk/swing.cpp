#include "agent/walk/swing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gs::agent::walk {

SwingShare swing_share(double s, double ramp) {
  s = std::clamp(s, 0.0, 1.0);
  if (!(ramp > 0.0)) {
    // quintic smoothstep
    const double u = 1.0 - s;
    return {s * s * s * (10.0 + s * (-15.0 + 6.0 * s)), 30.0 * s * s * u * u};
  }
  // half-cosine ramps of length rho at both ends, constant speed c = 1 / (1 - rho) between
  const double rho = std::min(ramp, 0.5), c = 1.0 / (1.0 - rho);
  auto rise = [&](double x) {  // w and dw/ds over the first ramp
    return SwingShare{c * (0.5 * x - rho / (2.0 * std::numbers::pi) * std::sin(std::numbers::pi * x / rho)),
                      c * 0.5 * (1.0 - std::cos(std::numbers::pi * x / rho))};
  };
  if (s < rho) return rise(s);
  if (s > 1.0 - rho) {
    const SwingShare m = rise(1.0 - s);
    return {1.0 - m.w, m.dw};
  }
  return {c * (0.5 * rho + (s - rho)), c};
}

SwingState swing_foot(const Pose2& from, const Pose2& to, double height, double period, double tau, double ramp) {
  const double s = std::clamp(tau / period, 0.0, 1.0);
  const double u = 1.0 - s;

  // vertical: quartic bump
  const double z = 16.0 * height * s * s * u * u;
  const double dz = 16.0 * height * 2.0 * s * u * (u - s) / period;

  // horizontal and yaw: the share of the way
  const SwingShare share = swing_share(s, ramp);
  const double w = share.w, dw = share.dw / period;
  const double dyaw = wrap_angle(to.theta - from.theta);

  SwingState out;
  out.pose = {from.x + w * (to.x - from.x), from.y + w * (to.y - from.y), z, wrap_angle(from.theta + w * dyaw)};
  out.velocity = {dw * (to.x - from.x), dw * (to.y - from.y), dz};
  return out;
}

}  // namespace gs::agent::walk
