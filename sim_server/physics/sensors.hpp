// What the physics reports to an agent each cycle, in SI units (rad, rad/s, m/s^2, N, m) and
// the frames the real server uses. The network layer converts these to the wire format.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace gs::sim::physics {

/// Which side a robot plays on.
enum class Team { left, right };

/// A point seen by the camera: distance (m), horizontal angle theta (rad, positive to the
/// left, 0 straight ahead) and vertical angle phi (rad, positive up), in the head's frame.
struct Polar {
  double dist = 0.0;
  double theta = 0.0;
  double phi = 0.0;
};

/// A named object in view: a flag (F1L...), a goal post (G1L...) or the ball (B).
struct SeenObject {
  std::string name;
  Polar pos;
};

/// Another robot's visible parts ("head", "rlowerarm", "llowerarm", "rfoot", "lfoot").
struct SeenPlayer {
  Team team = Team::left;
  int unum = 0;
  std::vector<SeenObject> parts;
};

/// A field line clipped to the view cone.
struct SeenLine {
  Polar begin;
  Polar end;
};

/// One See: everything inside the 120 x 120 degree view cone, plus ground truth when enabled
/// (world frame, flipped for the right team as the real server does).
struct VisionSense {
  std::vector<SeenObject> objects;
  std::vector<SeenPlayer> players;
  std::vector<SeenLine> lines;
  std::optional<Eigen::Vector3d> my_pos;   ///< camera (head) position, m
  std::optional<double> my_orien;          ///< heading of the camera's (head's) forward axis, rad (0 = +x)
  std::optional<Eigen::Vector3d> ball_pos; ///< m
};

/// Force resistance perceptor of one foot (or toe): total contact force and its force-weighted
/// centre, both in the foot's frame (model axes: x right, y forward, z up).
struct ForceSense {
  std::string name;  ///< "lf", "rf" (type 4 also "lf1", "rf1")
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N, force the ground exerts on the foot
};

/// Everything one robot perceives after a cycle.
struct Perception {
  double time = 0.0;                                  ///< simulation time, s
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();     ///< torso angular velocity, torso frame, rad/s
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();      ///< R^T((v - v_prev)/dt - g), torso frame, m/s^2
  std::vector<double> joint_angles;                   ///< rad, in RobotType::joints order
  std::vector<ForceSense> frp;                        ///< only the feet in contact this cycle
  std::optional<VisionSense> vision;                  ///< every VisionParams::interval_cycles cycles
  bool initialized = false;  ///< the robot's init was realized in this step (its agent's GS then names unum and team)
};

}  // namespace gs::sim::physics
