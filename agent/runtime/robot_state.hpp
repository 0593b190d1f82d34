// What the agent knows of its robot, rebuilt from each cycle's perception: joint angles, IMU,
// foot forces, game state and (when the server sends it) ground truth, plus estimates derived
// from them: torso tilt, measured ZMP and whether the robot has fallen. SI units throughout.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/robot_model.hpp"
#include "proto/agent_messages.hpp"

namespace gs::agent::runtime {

/// One foot's pressure reading, in the foot's frame (model axes: x right, y forward, z up).
struct FootForce {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N
};

/// The robot's state after the latest perception.
struct RobotState {
  /// The agent's clock, s: server cycles since the first perception, times the cycle (0.02 s),
  /// so exactly the same numbers whatever the server's clock reads (see StateEstimator).
  double time = 0.0;
  long cycle = 0;                    ///< server cycles since the first perception
  double server_time = 0.0;          ///< `(time (now T))` as the server sent it last, s
  long clock_irregular = 0;          ///< steps of `now` that were not a whole number of cycles
  std::string play_mode;
  double game_time = 0.0;            ///< s
  std::optional<int> unum;           ///< as the server assigned it
  std::optional<proto::Side> side;   ///< as the server assigned it
  std::vector<double> joint_angle;   ///< rad, indexed like model::RobotType::joints
  std::vector<bool> joint_seen;      ///< whether the server reported that joint this cycle
  /// Torso angular velocity, rad/s, in the walk's torso frame (x forward, y left, z up): x is
  /// the roll rate, y the pitch rate (+: leaning forward), z the yaw rate. The server sends it
  /// in the model's axes (x right, y forward); the estimator turns it.
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  /// Proper acceleration R^T (dv/dt - g), m/s^2, torso frame as `gyro` (+9.81 on z at rest).
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  std::optional<FootForce> left_foot;               ///< none when the foot is in the air
  std::optional<FootForce> right_foot;
  std::optional<Eigen::Vector3d> camera_pos;        ///< `mypos` (head), world, m: latest seen
  std::optional<double> camera_heading;             ///< `myorien`, rad: the camera's (head's) heading, latest seen
  std::optional<double> heading;                    ///< the torso's heading, rad: myorien less the head yaw hj1
  double ground_truth_time = -1.0;                  ///< server time of camera_pos, s
  /// The world's up direction seen in the torso frame, (0, 0, 1) when upright: the gyro
  /// integrated each cycle, pulled towards the accelerometer's direction (see StateEstimator).
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double up_z = 1.0;   ///< z of the torso's up vector in the world (1 upright, 0 lying)
  double pitch = 0.0;  ///< torso pitch from `up`, rad, + leaning forward
  double roll = 0.0;   ///< torso roll from `up`, rad, + leaning to the right
};

/// Folds perceptions into a RobotState for one robot type.
///
/// Time: the agent counts cycles instead of reading the server's clock. rcssserver3d keeps its
/// clock in a float and adds 0.02f each cycle; a free-running sync-mode server starts its first
/// agent hundreds or thousands of seconds in, where the sum is rounded at every addition, and
/// the printed `now` steps 0.03 (or 0.01) about once in 500 cycles although the physics stepped
/// 0.02 s. A walk driven by differences of `now` would then jump 10 ms within its plan, and the
/// origin of `now` would reach the last digits of every command. So each perception counts as
/// one cycle unless `now` moved by 0.035 s or more (a real-time server that skipped cycles),
/// when it counts round(step / 0.02) cycles; steps of `now` off the 20 ms grid by more than
/// 2 ms are counted in RobotState::clock_irregular.
///
/// Attitude: a complementary filter. Each cycle the world's up vector seen in the torso frame
/// turns against the measured rotation, up <- up - dt (omega x up), and is then pulled towards
/// the accelerometer's direction by dt / attitude_time_constant. Readings far from g (impacts,
/// flight: | |acc| - g | > 4 m/s^2) do not pull at all. The first perception with an
/// acceleration sets `up` from it, and so does `level_from_accelerometer()` (for a robot that
/// is known to stand still, e.g. after the trainer placed it).
/// NOTE: the accelerometer also reads the torso's own acceleration, which a walk's steps make
/// about 2-4 m/s^2 (and a slow weight shift looks exactly like a tilt); a slow pull (5 s)
/// averages it out, and the simulated gyro has no bias.
class StateEstimator {
 public:
  /// @param type the robot type, for the joint order and dimensions.
  explicit StateEstimator(const model::RobotType& type);

  /// Time constant of the pull of `up` towards the accelerometer while moving, s.
  static constexpr double attitude_time_constant = 5.0;
  /// The server's cycle, s (rcssserver3d and gaitswarm-sim: 0.02).
  static constexpr double cycle_seconds = 0.02;

  /// Updates the state with one cycle's perception.
  void update(const proto::Perception& p);

  /// Adds `rate` (rad/s, torso frame as RobotState::gyro) to the next perception's gyro reading,
  /// once: a measurement hook (the trial's Nudge) for a difference in what the server sent.
  void nudge_next_gyro(const Eigen::Vector3d& rate) { gyro_nudge_ = rate; }

  /// Sets the attitude from the latest accelerometer reading alone (call it when the robot stands
  /// still, e.g. after a placement: a teleport turns the torso without the gyro seeing it).
  void level_from_accelerometer();

  /// Turns a vector from the server's torso axes (model frame: x right, y forward, z up) into the
  /// walk's torso frame (x forward, y left, z up).
  [[nodiscard]] static Eigen::Vector3d from_model_axes(const Eigen::Vector3d& v) { return {v.y(), -v.x(), v.z()}; }

  /// The state after the latest update.
  [[nodiscard]] const RobotState& state() const { return state_; }

  /// The torso centre's height above the ground estimated from the camera position (ground
  /// truth) and the tilt, m; nothing when the server never sent `mypos`.
  [[nodiscard]] std::optional<double> torso_height() const;

  /// The torso centre's (x, y) in the world from the latest ground truth (the camera sits above
  /// the torso centre; its offset is undone with the tilt and heading), m.
  [[nodiscard]] std::optional<Eigen::Vector2d> torso_xy() const;

  /// The rotation from the torso frame to the levelled frame (z up, x along the torso's
  /// heading), from the estimated tilt.
  [[nodiscard]] Eigen::Matrix3d levelling() const;

  /// Whether the robot has fallen: torso up-vector z below 0.6, or torso below 0.25 m.
  [[nodiscard]] bool fallen() const;

 private:
  const model::RobotType& type_;
  double head_offset_;  // head centre above the torso centre, m
  RobotState state_;
  bool have_attitude_ = false;
  void derive_attitude();
  std::optional<double> last_now_;  // the previous perception's `now`
  Eigen::Vector3d gyro_nudge_ = Eigen::Vector3d::Zero();
  bool first_ = true;
  void advance_clock(const std::optional<double>& now);
};

/// The centre of pressure of both feet in the frame the foot poses are given in: each foot's
/// FRP centre is mapped by its pose (rotation and position of the foot body in that frame) and
/// the centres are weighted by the vertical forces. Nothing when no foot touches (or carries
/// less than 1 N). Foot frames are the model's (x right, y forward, z up).
[[nodiscard]] std::optional<Eigen::Vector3d> measured_zmp(const std::optional<FootForce>& left,
                                                          const Eigen::Matrix3d& left_rot,
                                                          const Eigen::Vector3d& left_pos,
                                                          const std::optional<FootForce>& right,
                                                          const Eigen::Matrix3d& right_rot,
                                                          const Eigen::Vector3d& right_pos);

}  // namespace gs::agent::runtime
