// The rcssserver3d NAO as data: robot types 0-4 with their bodies, joints and limits, the
// joint and contact defaults, and drag. Built once from data/nao_model.json (compiled into the
// program) and immutable afterwards; the physics builds its ODE world from it and the walk
// engine derives the leg geometry from it.
//
// Frame: the model's own frame at creation, with zero joint angles: +x = the robot's right,
// +y = its forward, +z = up; positions are relative to the torso centre. Units are SI: m, kg,
// rad, rad/s (the data file's degrees are converted when it is read).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace gs::model {

/// Collision and inertia shape of a body.
enum class Shape { box, sphere, capsule };

/// Contact surface parameters of one side of a contact (rcssserver3d mixes two sides by mean).
struct ContactParams {
  std::string name;
  bool bounce_mode = false;
  double bounce = 0.0;
  double min_bounce_vel = 0.0;  ///< m/s
  double soft_erp = 0.0;
  double soft_cfm = 0.0;
  double slip = 0.0;  ///< force-dependent slip, both directions (mu is infinite)
};

/// One rigid body of a robot.
struct Body {
  std::string name;
  Shape shape = Shape::box;
  double mass = 0.0;                        ///< kg
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< centre, relative to the torso centre
  Eigen::Vector3d size = Eigen::Vector3d::Zero(); ///< box edge lengths (box only)
  double radius = 0.0;                      ///< sphere and capsule
  double length = 0.0;                      ///< capsule cylinder length, along z
  bool collider = false;                    ///< whether it has a collision geometry
  std::string collider_name;                ///< name used by not_collide_with (may be empty)
  std::string contact;                      ///< key into RobotModels::contacts (empty: none)
  std::vector<std::string> not_collide_with;
  std::string frp;                          ///< FRP perceptor name ("lf", "rf", ...) or empty
};

/// One hinge joint: the child rotates about `axis` relative to the parent (right hand rule).
struct Joint {
  std::string effector;   ///< e.g. "lle3"
  std::string perceptor;  ///< e.g. "llj3"
  std::string parent;
  std::string child;
  int parent_body = -1;   ///< index into RobotType::bodies
  int child_body = -1;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< relative to the torso centre
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   ///< unit vector, model frame
  double min = 0.0;        ///< rad
  double max = 0.0;        ///< rad
  double max_speed = 0.0;  ///< rad/s
};

/// One robot type (0-4) of the heterogeneous NAO.
struct RobotType {
  int id = 0;
  std::vector<Body> bodies;   ///< bodies[0] is the torso
  std::vector<Joint> joints;  ///< in the data file's order
  double total_mass = 0.0;    ///< kg
  Eigen::Vector3d com_zero_pose = Eigen::Vector3d::Zero();  ///< CoM relative to torso centre
  double torso_height_standing = 0.0;  ///< torso centre above the sole, straight legs, m
  double head_top_above_torso = 0.0;   ///< m
  bool use_toe = false;
  double toe_length = 0.0;  ///< m (type 4)

  /// Index of the body named `name`, or -1.
  [[nodiscard]] int body_index(std::string_view name) const;
  /// Index of the joint whose perceptor (e.g. "llj3") or effector (e.g. "lle3") is `name`, or -1.
  [[nodiscard]] int joint_index(std::string_view name) const;
};

/// Parameters every hinge shares.
struct JointDefaults {
  double max_force = 10.0;  ///< motor force cap, N*m
  double cfm = 1e-8;
  double stop_cfm = 1e-8;
  double stop_erp = 0.8;
  double fudge_factor = 1e-5;
  double stop_bounce = 1.0;
};

/// Linear and angular drag, per body, not scaled by mass: F = -linear*v, T = -angular*omega.
struct Drag {
  double linear = 0.01;
  double angular = 0.01;
};

/// Everything in the model data file.
struct RobotModels {
  std::vector<RobotType> types;  ///< indexed by robot type id
  JointDefaults joint;
  std::map<std::string, ContactParams, std::less<>> contacts;
  Drag drag;
  Eigen::Vector3d creation_pos = Eigen::Vector3d(0.0, -1.0, 1.5);  ///< where a new torso appears

  /// The robot type `id`; throws std::out_of_range naming the id when there is none.
  [[nodiscard]] const RobotType& type(int id) const;
};

/// Parses the model data (the format of data/nao_model.json). Throws std::runtime_error naming
/// the missing or malformed key when the text does not describe a consistent model.
[[nodiscard]] RobotModels parse_robot_models(std::string_view json_text);

/// The rcssserver3d NAO models compiled into the program (parsed once, on first use).
[[nodiscard]] const RobotModels& nao_models();

}  // namespace gs::model
