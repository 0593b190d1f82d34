// Leg kinematics of the rcssserver3d NAO (every robot type), built from the model data:
// forward kinematics by the product of exponentials of the model's hinge anchors and axes, and
// a closed-form inverse kinematics that is exact despite the 45 degree hip yaw-pitch axis and
// the 5 mm offset between the ankle-pitch and ankle-roll axes.
//
// Frame: the torso frame, x forward, y left, z up, origin at the torso centre (the model data
// use x right, y forward, z up; they are converted here). The leg's end frame is the sole
// centre of the foot (centre of the foot's bottom face; for robot type 4 the centre of foot and
// toe together), axes parallel to the torso's at zero joint angles.
//
// Joint angles are exactly what the server's HJ perceptors report (in rad here) and what its
// hinges are driven to: right-hand rotations of the child body about the model's axis.
// Index i = 0..5 is lj1..lj6: lj1 hip yaw-pitch (axis (0, 1/sqrt2, -s/sqrt2), s = +1 left,
// -1 right), lj2 hip roll (x), lj3 hip pitch (-y), lj4 knee (-y), lj5 ankle pitch (-y), lj6
// ankle roll (x). So lj3 > 0 swings the thigh forward, lj4 < 0 bends the knee, lj5 > 0 lifts
// the toes. Toes (type 4, lj7) are held at zero.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "agent/walk/types.hpp"
#include "common/robot_model.hpp"

namespace gs::agent::walk {

/// Six leg joint angles lj1..lj6, rad.
using LegAngles = std::array<double, 6>;

/// One hinge of a leg in the torso frame at zero angles.
struct LegJoint {
  std::string name;  ///< perceptor name, e.g. "llj3"
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< m, torso frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   ///< unit, torso frame
  double min = 0.0;  ///< rad
  double max = 0.0;  ///< rad
};

/// One leg: its six hinges and its sole centre, torso frame, zero angles.
struct Leg {
  std::array<LegJoint, 6> joints;
  Eigen::Vector3d sole = Eigen::Vector3d::Zero();  ///< sole centre at zero angles, m
};

/// The leg geometry and mass distribution of one robot type.
class LegGeometry {
 public:
  /// Builds the geometry from the model data of `type` (gs::model::nao_models().type(id)).
  /// Throws std::runtime_error when the type's legs do not have the structure the closed-form
  /// IK needs (hip axes meeting in one point, roll axes along x, pitch axes along -y, the hip
  /// yaw-pitch axis perpendicular to x), naming the joint.
  [[nodiscard]] static LegGeometry from_model(const gs::model::RobotType& type);

  /// The leg of `side`.
  [[nodiscard]] const Leg& leg(Side side) const { return side == Side::left ? left_ : right_; }
  /// Robot type id.
  [[nodiscard]] int type_id() const { return type_id_; }
  /// The pelvis point: midpoint of the two hip joint centres, torso frame, m.
  [[nodiscard]] Eigen::Vector3d pelvis() const { return 0.5 * (left_.joints[0].anchor + right_.joints[0].anchor); }
  /// Height of the ankle-pitch axis above the sole, m (0.05 for every type).
  [[nodiscard]] double ankle_height() const { return left_.joints[4].anchor.z() - left_.sole.z(); }
  /// Sole length (heel to toe) and width, m.
  [[nodiscard]] double sole_length() const { return sole_length_; }
  [[nodiscard]] double sole_width() const { return sole_width_; }
  /// Pelvis height above the ankle-pitch axis with the knee at its straightest allowed angle, m.
  [[nodiscard]] double max_leg_height() const { return max_leg_height_; }

  /// Whole-body CoM in the torso frame for the given leg angles and shoulder pitches
  /// `arms` = {laj1, raj1} (head, the other arm joints and toes at zero angles), from the
  /// model's body masses and positions, m.
  [[nodiscard]] Eigen::Vector3d com(const LegAngles& left, const LegAngles& right,
                                    const std::array<double, 2>& arms = {0.0, 0.0}) const;

  /// Total mass, kg.
  [[nodiscard]] double mass() const { return mass_; }

 private:
  struct MassPoint {
    double mass;
    Eigen::Vector3d pos;  // torso frame, zero angles
    int leg;              // -1 torso-fixed, 0 left, 1 right
    int link;             // 0..5: the body moves with joint lj(link+1)
    int arm = -1;         // 0 left, 1 right: the body turns with the shoulder pitch (laj1, raj1)
  };
  struct Shoulder {
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // torso frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  };
  std::array<Shoulder, 2> shoulders_{};
  int type_id_ = 0;
  Leg left_, right_;
  std::vector<MassPoint> masses_;
  double mass_ = 0.0;
  double sole_length_ = 0.0, sole_width_ = 0.0, max_leg_height_ = 0.0;
};

/// Forward kinematics: the sole-centre frame of leg `side` in the torso frame for angles q
/// (any values; limits are not checked): T = e^(xi1 q1) ... e^(xi6 q6) T0, with xi_i the model's
/// hinge (anchor, axis) and T0 the sole frame at zero angles.
[[nodiscard]] Eigen::Isometry3d leg_fk(const LegGeometry& geometry, Side side, const LegAngles& q);

/// Result of the inverse kinematics.
struct IkResult {
  LegAngles q{};               ///< joint angles lj1..lj6, rad (finite even when not reachable)
  bool reachable = true;       ///< false when the sole pose cannot be reached at all (leg too short,
                               ///< or the knee would have to bend forward); q is then the nearest stretch
  bool within_limits = true;   ///< false when some angle is outside its model limits
  int limit_joint = -1;        ///< index (0..5) of the first joint outside its limits, or -1
  [[nodiscard]] bool ok() const { return reachable && within_limits; }
};

/// Closed-form inverse kinematics of leg `side` for a sole-centre pose `target` in the torso
/// frame. Steps: the ankle roll from the hip position seen from the foot; the ankle-pitch point;
/// the knee by the law of cosines; the ankle pitch by two atan2; the three hip angles by a
/// Z-X-Y Euler decomposition of the remaining rotation after undoing the hip yaw-pitch axis's
/// fixed tilt about x. Picks the solution with the knee bending backward and the hip roll in
/// range. Angles are not clamped to the limits; `within_limits` says whether they are inside.
[[nodiscard]] IkResult leg_ik(const LegGeometry& geometry, Side side, const Eigen::Isometry3d& target);

}  // namespace gs::agent::walk
