// Sensor feedback on the walk's targets, as pure functions: the torso attitude measured by the
// IMU (gyro and accelerometer) corrects the stance leg's ankle and hip angles, and the CoM
// measured through the leg kinematics moves the torso target before the IK. The gains are gait
// parameters (GaitParams::k_*), zero by default; every gain is corrective when positive.
//
// Sign conventions (torso frame x forward, y left, z up; see leg_kinematics.hpp for the joint
// axes). Pitch > 0 is a forward lean, roll > 0 a lean to the right. With the foot flat on the
// ground, lowering the ankle pitch lj5 tilts the shank backward and lowering the hip pitch lj3
// tilts the torso backward against the thigh, so a forward lean is answered by
//   d lj5 = -(k_ankle_pitch e_pitch + k_ankle_pitch_rate pitch_rate),  d lj3 = -k_hip_pitch e_pitch;
// raising the ankle roll lj6 and the hip roll lj2 tilts the shank and the pelvis to the left,
// so a lean to the right is answered by
//   d lj6 = +(k_ankle_roll e_roll + k_ankle_roll_rate roll_rate),      d lj2 = +k_hip_roll e_roll,
// where e_pitch = pitch - torso_pitch (the planned lean) and e_roll = roll.
// The corrections go to the stance leg in single support and to both legs otherwise.
// CoM feedback: the torso target moves by -k_com times the CoM error (measured minus planned CoM
// position relative to the stance sole, in the heading frame), and the legs are solved again.
#pragma once

#include <Eigen/Core>

#include "agent/walk/gait_params.hpp"
#include "agent/walk/leg_kinematics.hpp"
#include "agent/walk/walk_engine.hpp"

namespace gs::agent::walk {

/// The measured torso attitude, torso frame.
struct Attitude {
  double pitch = 0.0;       ///< rad, + leaning forward
  double roll = 0.0;        ///< rad, + leaning to the right
  double pitch_rate = 0.0;  ///< rad/s about the torso's y (left) axis, + pitching forward
  double roll_rate = 0.0;   ///< rad/s about the torso's x (forward) axis, + rolling to the right
};

/// Adds the attitude corrections of the file comment to `targets.joints` (nothing with zero
/// gains). Non-finite measurements are ignored (no correction).
void apply_attitude_feedback(const GaitParams& params, const Attitude& measured, WalkTargets& targets);

/// Moves `targets.torso` (and the pelvis) by -k_com * com_error in the ground plane, with
/// com_error = (forward, left) in the heading frame, m, clamped to 5 cm, and solves the legs again
/// (`solve_legs`). Nothing happens with k_com = 0 or a non-finite error.
void apply_com_feedback(const LegGeometry& geometry, const GaitParams& params, const Eigen::Vector2d& com_error,
                        WalkTargets& targets);

/// The CoM relative to the stance sole in the heading frame (x forward, y left), m, for leg
/// angles `legs` (llj1..rlj6) and shoulder pitches `arms`, with the torso rotated by `level`
/// (torso frame -> heading frame: the measured tilt, or the planned lean). The stance sole is
/// the support foot in single support and the middle of both soles otherwise.
[[nodiscard]] Eigen::Vector2d com_over_stance(const LegGeometry& geometry, const std::array<double, 12>& legs,
                                              const std::array<double, 2>& arms, const Eigen::Matrix3d& level,
                                              const WalkTargets& phase);

}  // namespace gs::agent::walk
