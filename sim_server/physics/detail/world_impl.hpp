// Internal state of a World and the pipeline stages that act on it (one .cpp per stage:
// robot_build, joints, contacts, perceptors, vision, step, partitions). Not part of the public
// API.
//
// A World is one or more partitions, each an ODE world with its own collision space and copies
// of the static field. With robot collisions on, partition 0 holds every robot and the ball (the
// real server's single world). With them off, every robot gets a partition of its own (robots
// can touch nothing of each other) and partition 0 keeps the ball; the ball moves into the
// partition of a robot it is about to touch. Partitions are stepped independently, on as many
// threads as WorldOptions::threads, and the results do not depend on that number.
#pragma once

#include "sim_server/physics/world.hpp"

#include <ode/ode.h>

#include <Eigen/Geometry>

#include <array>
#include <atomic>
#include <deque>
#include <memory>
#include <stdexcept>
#include <map>
#include <optional>
#include <random>

namespace gs::sim::physics::detail {

/// Thrown by our ODE error and debug handlers (which must not return).
struct OdeFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// ODE messages seen so far (all worlds; ODE's handlers are process-wide).
inline std::atomic<std::uint64_t> ode_message_count{0};

/// What collide stores in each geom's data pointer.
struct GeomTag {
  enum Kind { ground, obstacle, ball, robot_part } kind = ground;
  RobotId robot = 0;
  int body = -1;            ///< robot body index
  const SurfaceSide* surface = nullptr;
};

/// A beam command waiting to be realized.
struct BeamCommand {
  double x = 0.0, y = 0.0, angle = 0.0;
};

/// One contact joint that touches a foot with an FRP perceptor.
struct FootContact {
  dJointFeedback* feedback = nullptr;
  bool foot_is_body1 = true;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
};

/// FRP state of one foot.
struct FootSensor {
  std::string name;
  int body = -1;
  std::vector<FootContact> contacts;   ///< this cycle's
  Eigen::Vector3d last_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_force = Eigen::Vector3d::Zero();
};

struct Partition;

/// One robot in the world.
struct Robot {
  RobotId id = 0;
  int type = 0;
  Team team = Team::left;
  int unum = 0;
  const model::RobotType* model = nullptr;
  Partition* part = nullptr;           ///< the partition its bodies live in
  dSpaceID space = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<dGeomID> geoms;          ///< per body, null when it has no collider
  std::vector<dJointID> joints;        ///< per model joint
  std::vector<GeomTag> tags;           ///< per body (stable addresses: never resized after build)
  // commands: `incoming` since the last step, then `queued` for the delayed realization
  std::vector<std::optional<double>> incoming;
  std::vector<std::deque<std::optional<double>>> queued;
  std::optional<BeamCommand> incoming_beam;
  std::deque<std::optional<BeamCommand>> queued_beam;
  bool incoming_init = false;          ///< the agent's init, realized like an effector
  std::deque<bool> queued_init;
  // sensor state
  Eigen::Vector3d acc_last_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  std::vector<FootSensor> feet;
  Eigen::Vector3d calibration_error = Eigen::Vector3d::Zero();
  Perception perception;
  /// steps since creation: a See after the second (the agent's first perception, see the
  /// server) and then every VisionParams::interval_cycles steps, like the real server's
  /// per-agent perceptor cycle
  std::uint64_t steps = 0;
  // where a fault reset puts the robot
  double home_x = 0.0, home_y = 0.0, home_heading = 0.0;
  bool placed = false;  ///< moved from the creation point (init, beam, trainer): then it meets other robots
};

/// One ODE world with its collision space, the static field and the robots in it.
struct Partition {
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contact_group = nullptr;
  dThreadingImplementationID threading = nullptr;
  dThreadingThreadPoolID ode_pool = nullptr;  ///< ODE's island threads (WorldOptions::ode_threads)
  dGeomID ground_geom = nullptr;
  std::vector<dGeomID> obstacle_geoms;
  std::vector<RobotId> robots;              ///< in id order
  bool has_ball = false;
  std::deque<dJointFeedback> feedback;      ///< this cycle's contact feedback (stable addresses)
  // results of the current step, merged by World::step on the calling thread
  std::vector<RobotId> faults;
  std::uint64_t resets = 0;
  std::uint64_t ode_errors = 0;
  double ode_seconds = 0.0;
  double work_seconds = 0.0;
};

class StepPool;  // detail/step_pool.hpp

/// Everything mutable of a World.
struct WorldImpl {
  const SimModel* model = nullptr;
  WorldOptions options;
  bool separate = false;               ///< one partition per robot (robot collisions off)
  std::vector<std::unique_ptr<Partition>> partitions;  ///< [0]: the ball's home
  Partition* ball_part = nullptr;      ///< where the ball is now
  dBodyID ball_body = nullptr;         ///< changes when the ball moves to another partition
  dGeomID ball_geom = nullptr;
  GeomTag ground_tag, obstacle_tag, ball_tag;
  std::map<RobotId, Robot> robots;     ///< ordered: every stage visits robots in id order
  RobotId next_id = 1;
  bool beams_enabled = true;           ///< World::enable_beams
  WorldStats stats;
  std::vector<RobotId> last_faults;    ///< robots reset in the current step
  /// where the next robot of each team (left, right) is put by its init (GameStateAspect's
  /// RequestInitPosition: a column along y at the own goal line, 3 AgentRadius apart)
  std::array<Eigen::Vector3d, 2> init_pos{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::uint64_t cycle = 0;
  float clock32 = 0.0f;                 ///< ClockMode::float32: the clock as rcssserver3d keeps it
  std::mt19937_64 rng;
  std::unique_ptr<StepPool> pool;        ///< steps the partitions (threads - 1 helpers)
  std::vector<Partition*> busy;          ///< this step's partitions with something awake

  [[nodiscard]] Robot& robot(RobotId id);
  [[nodiscard]] const Robot& robot(RobotId id) const;
  /// What the perceptions' clock reads after `cycle` steps (WorldOptions::clock).
  [[nodiscard]] double clock_reading() const {
    return options.clock == ClockMode::float32 ? static_cast<double>(clock32)
                                               : options.clock_origin + static_cast<double>(cycle) * model->world.step;
  }
  WorldImpl();
  ~WorldImpl();
};

// ---- partitions.cpp: ODE worlds, the ball's moves, the helper threads ---------------------
/// A new partition with the world settings of `w` and a copy of the static field.
Partition& add_partition(WorldImpl& w);
/// Destroys partition `p` (which must hold no robot and not the ball).
void remove_partition(WorldImpl& w, Partition& p);
void destroy_partition(Partition& p);
/// Separate partitions: moves the ball into the partition of the robot it is about to touch,
/// or back home when it is clear of every robot.
void place_ball(WorldImpl& w);
/// Moves the ball (body state, forces, sleep state) into partition `to`.
void move_ball(WorldImpl& w, Partition& to);

// ---- robot_build.cpp: creating, placing and destroying robots ------------------------------
void build_robot(WorldImpl& w, Robot& r);
void destroy_robot(WorldImpl& w, Robot& r);
/// Rotates and moves all bodies so that the torso has rotation `torso_rot` at `torso_pos`,
/// keeping the joint configuration; zeroes all velocities (SoccerBase::MoveAndRotateAgent: a
/// sleeping robot stays asleep, an awake one keeps its idle count).
void place_robot(Robot& r, const Eigen::Vector3d& torso_pos, const Eigen::Matrix3d& torso_rot);
/// Puts every body back to the zero-angle pose around the torso pose, velocities zero.
void reset_pose(Robot& r, const Eigen::Vector3d& torso_pos, const Eigen::Matrix3d& torso_rot);
[[nodiscard]] Eigen::Matrix3d rot_of(dBodyID b);
[[nodiscard]] Eigen::Vector3d vec_of(const dReal* v);

// ---- joints.cpp: effectors, inits, beams and drag ---------------------------------------------
/// The first init position of each team, as the real server sets them up.
void reset_init_positions(WorldImpl& w);
/// The inits due in this step (before the accelerometers read: the real server's order).
void realize_inits(WorldImpl& w);
/// The hinge effectors and beams due in this step (after the accelerometers read).
void realize_commands(WorldImpl& w);
/// Drag on the robots (and the ball, when there) of one partition.
void apply_drag(WorldImpl& w, Partition& p);

// ---- contacts.cpp: collision detection and contact joints ----------------------------------
/// Contacts of one partition: its space against itself.
void collide(WorldImpl& w, Partition& p);

// ---- perceptors.cpp: HJ, GYR, ACC (pre- and post-physics parts), FRP, time ----------------
/// The accelerometers of every robot, before this step's commands (on one thread).
void sense_acc(WorldImpl& w);
/// `awake` false: nothing in the partition moves this step, and the feet keep their contacts.
void sense_before_physics(WorldImpl& w, Partition& p, bool awake);
/// Everything but vision, for the robots of one partition.
void sense_after_physics(WorldImpl& w, Partition& p);
/// See for every robot when due this cycle (on one thread: the noise draws are in robot order).
void sense_vision(WorldImpl& w);

// ---- vision.cpp: the See perceptor ----------------------------------------------------------
[[nodiscard]] VisionSense see(WorldImpl& w, Robot& r);

// ---- step.cpp: fault check and the standing reset ---------------------------------------------
/// Resets every robot of `p` with a non-finite or exploding body (and the ball, when there);
/// returns how many.
int check_faults(WorldImpl& w, Partition& p);
/// Standing pose at (x, y) facing `heading` (rad, 0 = +x), commands dropped.
void stand_robot(Robot& r, double x, double y, double heading);

}  // namespace gs::sim::physics::detail
