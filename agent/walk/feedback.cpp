#include "agent/walk/feedback.hpp"

#include <algorithm>
#include <cmath>

namespace gs::agent::walk {
namespace {

// which legs carry the body: the support leg in single support, both otherwise
std::array<bool, 2> stance_legs(const WalkTargets& t) {
  if (t.phase == SupportPhase::single_support) return {t.support == Side::left, t.support == Side::right};
  return {true, true};
}

LegAngles leg_of(const std::array<double, 12>& q, std::size_t base) {
  return {q[base], q[base + 1], q[base + 2], q[base + 3], q[base + 4], q[base + 5]};
}

}  // namespace

void apply_attitude_feedback(const GaitParams& params, const Attitude& m, WalkTargets& targets) {
  if (!(std::isfinite(m.pitch) && std::isfinite(m.roll) && std::isfinite(m.pitch_rate) && std::isfinite(m.roll_rate)))
    return;
  const double e_pitch = m.pitch - params.torso_pitch;
  const double d_ankle_pitch = -(params.k_ankle_pitch * e_pitch + params.k_ankle_pitch_rate * m.pitch_rate);
  const double d_hip_pitch = -params.k_hip_pitch * e_pitch;
  const double d_ankle_roll = params.k_ankle_roll * m.roll + params.k_ankle_roll_rate * m.roll_rate;
  const double d_hip_roll = params.k_hip_roll * m.roll;

  // the stance leg(s): indices lj2 = 1, lj3 = 2, lj5 = 4, lj6 = 5 from each leg's base
  const auto stance = stance_legs(targets);
  for (std::size_t leg = 0; leg < 2; ++leg) {
    if (!stance[leg]) continue;
    const std::size_t base = 6 * leg;
    targets.joints[base + 1] += d_hip_roll;
    targets.joints[base + 2] += d_hip_pitch;
    targets.joints[base + 4] += d_ankle_pitch;
    targets.joints[base + 5] += d_ankle_roll;
  }
}

void apply_com_feedback(const LegGeometry& geometry, const GaitParams& params, const Eigen::Vector2d& com_error,
                        WalkTargets& targets) {
  if (params.k_com == 0.0 || !com_error.allFinite()) return;
  constexpr double max_error = 0.05;
  const Eigen::Vector2d e = com_error.cwiseMax(-max_error).cwiseMin(max_error);

  // the shift, from the heading frame to the world
  const double c = std::cos(targets.torso_yaw), s = std::sin(targets.torso_yaw);
  const Eigen::Vector2d shift = -params.k_com * Eigen::Vector2d(c * e.x() - s * e.y(), s * e.x() + c * e.y());
  targets.torso.head<2>() += shift;
  targets.pelvis.head<2>() += shift;
  solve_legs(geometry, targets);
}

Eigen::Vector2d com_over_stance(const LegGeometry& geometry, const std::array<double, 12>& legs,
                                const std::array<double, 2>& arms, const Eigen::Matrix3d& level,
                                const WalkTargets& phase) {
  const LegAngles left = leg_of(legs, 0), right = leg_of(legs, 6);
  const Eigen::Vector3d com = level * geometry.com(left, right, arms);
  const Eigen::Vector3d l = level * leg_fk(geometry, Side::left, left).translation();
  const Eigen::Vector3d r = level * leg_fk(geometry, Side::right, right).translation();
  Eigen::Vector3d sole = 0.5 * (l + r);
  if (phase.phase == SupportPhase::single_support) sole = phase.support == Side::left ? l : r;
  return (com - sole).head<2>();
}

}  // namespace gs::agent::walk
