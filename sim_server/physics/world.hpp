// The mutable simulation: an ODE world with many robots, the ball and the field, stepped as
// rcssserver3d steps it. The World reads an immutable SimModel and owns all mutable state.
//
// Cycle semantics (as the real server): effector and beam commands given between two calls of
// step() are realized in the pre-physics phase of the step `WorldParams::action_delay_cycles`
// calls later (default 1: a command sent in reply to perception k shows first in perception
// k+2); so are inits. Trainer-style placement (move, set position, reset, ball) takes effect immediately.
#pragma once

#include "sim_server/physics/sensors.hpp"
#include "sim_server/physics/sim_model.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

namespace gs::sim::physics {

/// A handle to a robot of a World; stays valid until the robot is removed.
using RobotId = std::uint32_t;

/// Options of one World: what the trainer or the experiment chooses, not the physics itself.
/// How the perceptions' clock `(time (now T))` runs (the physics always steps WorldParams::step).
enum class ClockMode {
  /// origin + cycles x step, in double: every step reads exactly 0.02 s (the default).
  exact,
  /// rcssserver3d's clock: SimulationServer keeps its time in a float and adds the float step
  /// (0.02f) to it each cycle. Far from zero the sum is rounded to the float grid at every
  /// addition, so the printed `now` drifts against the 20 ms grid: from 512 s to 4096 s each
  /// cycle adds 0.0200195 s and one step in 512 reads 0.03; from 256 s to 512 s, 0.0199890 s and
  /// one in 910 reads 0.01. A free-running sync-mode server spins idle until its first agent
  /// connects, so its clock starts hundreds to thousands of seconds in (docs/transfer.md).
  float32,
};

struct WorldOptions {
  bool robot_collisions = true;   ///< false: each robot touches only the field and the ball
  bool vision_noise = false;      ///< the seeded noise model of RestrictedVisionPerceptor
  bool ground_truth = true;       ///< mypos / myorien (the camera's) in every See
  bool ground_truth_ball = false; ///< ballpos in every See
  bool beam_noise = false;        ///< 0.05 m / 10 deg uniform noise on beams (real server default: on)
  bool beam_anywhere = false;     ///< allow beams outside the own half
  /// A robot sees after its second step (its agent's first perception on the real server) and
  /// then every VisionParams::interval_cycles steps; a phase p makes that p steps earlier.
  int vision_phase = 0;
  /// Threads that step the World's partitions (the calling thread is one of them), 1..16. With
  /// robot collisions off every robot is a partition of its own, so robots are stepped side by
  /// side; the states are bit for bit the same for every thread count.
  int threads = 1;
  /// ODE's own threaded island stepping inside the one shared world (robot collisions on only),
  /// 1..16. Faster with many robots, but NOT bit-reproducible: ODE splits the work of an island
  /// over its threads, and the rounding then depends on the scheduling.
  int ode_threads = 1;
  std::uint64_t seed = 1;         ///< seeds vision and beam noise
  ClockMode clock = ClockMode::exact;  ///< the perceptions' clock (the physics is the same)
  /// The clock's reading before the first step, s (0..1e6). ClockMode::float32: the float sum of
  /// as many cycles of 0.02f as it takes to read the origin (to two decimals), as the real
  /// server's clock after that many idle cycles.
  double clock_origin = 0.0;
};

/// Counters a caller may log: the library does not log itself.
struct WorldStats {
  std::uint64_t cycles = 0;          ///< steps taken
  std::uint64_t fault_resets = 0;    ///< robots reset after a NaN or exploding state
  std::uint64_t ode_errors = 0;      ///< ODE errors or failed internal checks caught in a step
  std::uint64_t ode_messages = 0;    ///< ODE messages (e.g. LCP warnings), not printed
  double ode_seconds = 0.0;          ///< time inside dSpaceCollide and dWorldStep, summed over threads
  double work_seconds = 0.0;         ///< time inside step(), summed over threads
  double cycle_seconds = 0.0;        ///< wall time inside step(), all stages
  std::uint64_t ball_moves = 0;      ///< the ball changed partitions (robot collisions off)
  std::uint64_t ball_conflicts = 0;  ///< steps with robots of two partitions near the ball: it
                                     ///< touched only the one whose partition it was in
};

/// Pose and velocity of one rigid body, world frame (for tests, trainers and monitors).
struct BodyState {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();       ///< centre of mass, m
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();   ///< body to world
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();       ///< m/s
  Eigen::Vector3d ang_vel = Eigen::Vector3d::Zero();   ///< rad/s
};

namespace detail {
struct WorldImpl;
}

/// Many robots, a ball and the field: one ODE world when robots collide, one per robot when they
/// do not (see WorldOptions::threads). Not thread safe (step() uses its own helper threads); the
/// copy of ODE it uses is initialised on first construction. Construction throws std::invalid_argument for a bad
/// option (naming it) and std::runtime_error when ODE cannot be set up.
class World {
 public:
  /// Creates the field and the ball (at the centre spot) from `model`, which must outlive the
  /// World. `options.threads` and `options.ode_threads` must be 1..16, and ode_threads > 1
  /// needs robot collisions.
  World(const SimModel& model, const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // ---- robots --------------------------------------------------------------------------------

  /// Adds a robot of type `type` (0..4) as the real server creates one: torso at the model's
  /// creation position (0, -1, 1.5) m, all joints at zero; it falls unless beamed. Throws
  /// std::out_of_range for an unknown type.
  RobotId add_robot(int type, Team team, int unum);
  /// Sets team and uniform number (what the agent's init gives after the robot was created by
  /// its scene message); throws std::out_of_range for an unknown id.
  void set_robot_identity(RobotId id, Team team, int unum);
  /// Removes a robot and all its bodies; throws std::out_of_range for an unknown id.
  void remove_robot(RobotId id);
  /// Whether `id` names a robot of this world.
  [[nodiscard]] bool has_robot(RobotId id) const;
  /// The ids of all robots, in the order they were added.
  [[nodiscard]] std::vector<RobotId> robots() const;
  /// Robot type id, team and uniform number of a robot (throws std::out_of_range).
  [[nodiscard]] int robot_type(RobotId id) const;
  [[nodiscard]] Team robot_team(RobotId id) const;
  [[nodiscard]] int robot_unum(RobotId id) const;
  /// The model of the robot's type.
  [[nodiscard]] const model::RobotType& robot_model(RobotId id) const;

  // ---- commands ------------------------------------------------------------------------------

  /// Sets the target velocity (rad/s) of the hinge whose effector or perceptor is called `name`
  /// ("lle3" or "llj3"); see the class comment for when it acts. It is clamped to the joint's
  /// max speed and written to the motor only while the angle is strictly inside the limits;
  /// it persists until changed. Returns false (and does nothing) for an unknown name.
  bool set_effector(RobotId id, std::string_view name, double velocity);
  /// The same by joint index (RobotType::joints order); throws std::out_of_range.
  void set_effector(RobotId id, int joint, double velocity);
  /// The agent's init (after set_robot_identity): realized like an effector, it puts the robot
  /// at its team's next init position (the real server's column along the own goal line: left
  /// (-L/2 + 2r, W/2 - 2r), then 3r further to -y each, r = 0.4 m), facing the opponent's goal,
  /// and marks that step's perception `initialized`.
  void init(RobotId id);
  /// The agent's beam (x, y in m, angle in rad, 0 facing the opponent goal) in the team's own
  /// coordinates. Realized like an effector, when beams are enabled (enable_beams) in the step
  /// that realizes it; puts the torso upright at the beam height with the joint angles kept,
  /// zero velocities.
  void beam(RobotId id, double x, double y, double angle);
  /// Whether the beams realized from the next step on take effect (the game's rule, which
  /// depends on the play mode, decides); enabled when the World is built.
  void enable_beams(bool enabled);

  // ---- trainer placement (immediate) --------------------------------------------------------

  /// Puts the robot back to standing: all joints at zero angle and velocity, motors at zero,
  /// torso upright at (x, y) world with the soles on the ground, facing `heading` (rad, world,
  /// 0 = +x), all body velocities zero, pending commands dropped.
  void reset_robot(RobotId id, double x, double y, double heading);
  /// Trainer `move`: torso to `pos` (world, m), turned to `rot` (rad; 0 faces +y, -pi/2 faces
  /// +x, as the monitor protocol), joint angles kept, velocities zero.
  void move_robot(RobotId id, const Eigen::Vector3d& pos, double rot);
  /// Trainer `pos`: torso to `pos` (world, m), orientation and joint angles kept, velocities zero.
  void set_robot_position(RobotId id, const Eigen::Vector3d& pos);
  /// Ball position (world, m), its velocities set to zero.
  void set_ball_position(const Eigen::Vector3d& pos);
  /// Ball linear velocity (world, m/s).
  void set_ball_velocity(const Eigen::Vector3d& vel);

  // ---- stepping and reading -------------------------------------------------------------------

  /// Advances one cycle (WorldParams::step seconds): realize commands, drag, collisions, one
  /// dWorldStep, perceptors, fault check. Never throws for simulation faults.
  void step();
  /// The perception of robot `id` after the last step (before any step: after creation).
  [[nodiscard]] const Perception& perception(RobotId id) const;
  /// Simulation time, s (cycles x step).
  [[nodiscard]] double time() const;
  /// What the perceptions' clock reads now, s (WorldOptions::clock and clock_origin).
  [[nodiscard]] double clock() const;
  /// Counters and timings.
  [[nodiscard]] const WorldStats& stats() const;
  /// The robots the last step reset after a NaN or exploding state (for the caller's warning).
  [[nodiscard]] const std::vector<RobotId>& last_fault_resets() const;

  /// State of body `body` (RobotType::bodies index) of a robot; throws std::out_of_range.
  [[nodiscard]] BodyState body_state(RobotId id, int body) const;
  /// Current angle (rad) and rate (rad/s) of a joint (RobotType::joints index).
  [[nodiscard]] double joint_angle(RobotId id, int joint) const;
  [[nodiscard]] double joint_rate(RobotId id, int joint) const;
  /// The camera (head body) position, world frame, m.
  [[nodiscard]] Eigen::Vector3d camera_position(RobotId id) const;
  /// Ball state, world frame.
  [[nodiscard]] BodyState ball_state() const;
  /// Mass (kg) of the ODE bodies of a robot and their centre of mass (world frame, m).
  [[nodiscard]] double robot_mass(RobotId id) const;
  [[nodiscard]] Eigen::Vector3d robot_com(RobotId id) const;
  /// Whether any body of the robot is awake (ODE auto-disable).
  [[nodiscard]] bool robot_awake(RobotId id) const;

  /// Test hook: overwrites the torso linear velocity (world, m/s) as a fault would.
  void inject_torso_velocity(RobotId id, const Eigen::Vector3d& vel);

 private:
  std::unique_ptr<detail::WorldImpl> impl_;
};

}  // namespace gs::sim::physics
