// The immutable simulation model: robot types (from common/robot_model), field, ball, world
// and sensor parameters, built once and shared read-only by every World. It mirrors the
// rcssserver3d 0.7.x scene (see /work/shared/protocol/server-facts.md); all values are SI.
//
// Frames: world +x points at the right (opponent's, for the left team) goal, +z up, origin at
// the field centre. Robot bodies use the model frame of common/robot_model.hpp (x right,
// y forward, z up) at creation.
#pragma once

#include "common/robot_model.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gs::sim::physics {

/// One side's contact surface parameters, as a SimSpark ContactJointHandler holds them: each
/// value is used only when its mode flag is on. Two sides are mixed per contact by
/// `mix_surfaces` (mean when both sides set a value, the one side's value otherwise).
struct SurfaceSide {
  bool soft_erp_mode = false;
  double soft_erp = 0.0;
  bool soft_cfm_mode = false;
  double soft_cfm = 0.0;
  bool slip_mode = false;
  double slip = 0.0;          ///< force-dependent slip, both friction directions, m/(s N)
  bool bounce_mode = false;
  double bounce = 0.0;        ///< restitution 0..1
  double bounce_vel = 0.0;    ///< minimum incoming speed for bounce, m/s
};

/// The mixed surface of one contact pair (friction coefficient mu is always infinite).
struct SurfaceMix {
  bool soft_erp_mode = false;
  double soft_erp = 0.0;
  bool soft_cfm_mode = false;
  double soft_cfm = 0.0;
  bool slip_mode = false;
  double slip = 0.0;
  bool bounce_mode = false;
  double bounce = 0.0;
  double bounce_vel = 0.0;
};

/// Mixes two sides as SimSpark's ContactJointHandler does (in single precision, like the real
/// server): a value both sides set is averaged, a value one side sets is taken from it.
[[nodiscard]] SurfaceMix mix_surfaces(const SurfaceSide& a, const SurfaceSide& b);

/// World-wide physics settings of the real server.
struct WorldParams {
  double step = 0.02;                                ///< s per cycle, one dWorldStep each
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< m/s^2
  double erp = 0.2;                                  ///< world ERP (ODE default)
  double cfm = 1e-5;                                 ///< world CFM
  double contact_surface_layer = 0.001;              ///< m
  int max_contacts = 4;                              ///< contact points per geom pair
  bool auto_disable = true;                          ///< ODE auto-disable with ODE's defaults
  double beam_height = 0.4;                          ///< torso centre z after a beam (AgentRadius), m
  /// Commands given before step n act in step n + delay: with 1, a reply to perception k shows
  /// first in perception k+2, as on the real server (its agent messages are realized one cycle late).
  int action_delay_cycles = 1;
  /// ACC low-pass weight k: a = k a_prev + (1-k) a_raw. NOTE: some SimSpark sources filter with
  /// k = 0.9; the motion_squat recording of the real 0.7.x server matches k = 0 to print precision.
  double acc_filter = 0.0;
};

/// The ball (rcssserver3d ball.rsg and naosoccersim.rb).
struct BallModel {
  double radius = 0.042;        ///< m
  double mass = 0.026;          ///< kg
  double linear_drag = 0.01;    ///< N per m/s (force -c v, not mass scaled)
  double angular_drag = 0.00005;  ///< N m per rad/s (its own drag controller: 0.01 would make a rolling ball's
                                 ///< explicit torque overshoot every step)
  SurfaceSide surface;
};

/// A straight field line, world frame, z = 0.
struct FieldLine {
  Eigen::Vector3d begin = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
};

/// A named landmark (flags F1L.., goal posts G1L..), world frame.
struct Landmark {
  std::string name;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
};

/// A static box obstacle (goal walls and bar), world frame, axis aligned.
struct StaticBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// The field: ground plane, goals as obstacles, landmarks and lines for vision.
struct FieldModel {
  double length = 30.0;        ///< m, along x
  double width = 20.0;         ///< m, along y
  double goal_width = 2.1;     ///< m
  double goal_depth = 0.6;     ///< m
  double goal_height = 0.8;    ///< m
  SurfaceSide ground;
  SurfaceSide obstacle;        ///< goal boxes: SimSpark's default handler (bounce only)
  std::vector<StaticBox> goal_boxes;
  std::vector<Landmark> landmarks;
  std::vector<FieldLine> lines;
};

/// Vision (RestrictedVisionPerceptor) parameters.
struct VisionParams {
  double h_cone = 2.0943951023931953;   ///< full horizontal view cone, rad (120 deg)
  double v_cone = 2.0943951023931953;   ///< full vertical view cone, rad (120 deg)
  int interval_cycles = 3;              ///< a See every this many cycles
  double sigma_dist_percent = 0.0965;   ///< distance noise sigma, percent of the distance
  double sigma_theta = 0.148 * 3.14159265358979323846 / 180.0;   ///< rad
  double sigma_phi = 0.1225 * 3.14159265358979323846 / 180.0;    ///< rad
  double calibration_error = 0.005;     ///< uniform +-, m, fixed per robot
  double min_distance = 0.1;            ///< objects closer than this are not seen, m
};

/// Everything the physics reads and never writes.
struct SimModel {
  model::RobotModels robots;
  std::vector<SurfaceSide> robot_surface;  ///< per contact key in robots.contacts, same order
  std::vector<std::string> robot_surface_keys;
  WorldParams world;
  FieldModel field;
  BallModel ball;
  VisionParams vision;

  /// The surface side of robot contact key `key` ("nao_default", ...); throws
  /// std::out_of_range naming the key when it is unknown.
  [[nodiscard]] const SurfaceSide& robot_side(const std::string& key) const;
};

/// Builds the model of the real server from robot data (default: the compiled-in NAO data).
/// Throws std::invalid_argument naming a parameter when the data are inconsistent.
[[nodiscard]] SimModel make_sim_model(const model::RobotModels& robots = model::nao_models());

}  // namespace gs::sim::physics
