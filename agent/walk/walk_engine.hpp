// The walk engine of paper §2: from gait parameters, a robot type and a walk request, the
// footstep plan, the ZMP reference (Eq. 2), the vertical CoM (Eq. 1), the horizontal CoM by
// Kagami's method (Eqs. 5-12, see com_solver.hpp), the swing foot and the 12 leg joint angles,
// as functions of time. No globals, no I/O: the engine is a value that plans ahead lazily.
//
// Frames and units: world frame of the plan (x forward at the start, y left, z up, origin on
// the ground midway between the starting feet), SI units (m, s, rad). Time t = 0 is the start
// of the plan; the robot should stand in `standing_pose()` at t = 0.
//
// Reference heights (see gait_params.hpp): c_z of Eq. 1 is the pelvis point's height above the
// ankle-pitch axes, so the pelvis is at c_z + ankle_height (0.05 m) above the ground. The
// pendulum of Eqs. 3-12 uses the whole-body CoM height above the ground, c_z +
// pendulum_offset(), where the offset is the model's CoM height above the sole minus a0 in the
// standing pose (legs from the IK, head at zero, arms at arm_pitch); 0.091 m for type 0 with
// the arms forward (so the pendulum is 0.286 m high for a0 = 0.195 m).
// Horizontally the CoM is x_f ahead of the pelvis point along the torso heading. The torso
// leans forward by torso_pitch about the pelvis point (0: upright, the paper's walk). The
// pendulum is the whole robot, but its legs are a third of the mass: with com_tracking w the
// pelvis also moves against w times the shift of the model's whole-body CoM (legs from the IK)
// relative to the pelvis since the standing pose, so that with w = 1 the whole-body CoM follows
// the pendulum's (x, y) while the legs swing.
//
// Infeasible vertical trajectories (g + cdd_z <= 0, e.g. paper Table 2 near the step ends) are
// clamped in the solve: h_i uses max(g + cdd_z, min_support_accel), so the plan stays finite and
// diagonally dominant; `feasibility()` reports the gait as infeasible with the reason and how
// much, so an optimizer can penalise it (the engine itself never rejects it).
//
// Receding window: the CoM is solved once per step (at the middle of each single support, and
// at t = 0) over a window reaching `preview_steps` steps beyond the next replanning point, with
// its first sample pinned to the CoM already planned there and zero velocity at its far end
// (exact where the plan ends at rest); only the samples up to the next replanning point are
// kept. At t = 0 the pinned standing CoM takes the small velocity the plan needs (a start_hold
// of 0.5 s keeps it to a few mm/s).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "agent/walk/com_solver.hpp"
#include "agent/walk/footsteps.hpp"
#include "agent/walk/gait_params.hpp"
#include "agent/walk/leg_kinematics.hpp"
#include "agent/walk/references.hpp"
#include "agent/walk/types.hpp"

namespace gs::agent::walk {

/// Numerical and timing options of the engine (not optimised).
struct WalkOptions {
  double plan_dt = 0.005;          ///< pendulum grid step, s (0.001 - 0.02)
  int preview_steps = 8;           ///< window length in steps (>= 4; see the walk notes)
  double min_support_accel = 1.0;  ///< clamp of g + cdd_z in the solve, m/s^2 (> 0)
  PlanTiming timing;               ///< start and stop phases
  double change_delay = 1.0;       ///< set_request keeps this many more steps (in step periods), >= 0
};

/// The support situation at an instant.
enum class SupportPhase { stand, double_support, single_support };

/// Names of the 12 joints in `WalkTargets::joints`, in order.
inline constexpr std::array<std::string_view, 12> leg_joint_names{
    "llj1", "llj2", "llj3", "llj4", "llj5", "llj6", "rlj1", "rlj2", "rlj3", "rlj4", "rlj5", "rlj6"};

/// Everything the walk wants at one instant. World frame, SI units.
struct WalkTargets {
  double t = 0.0;                                          ///< s since the start of the plan
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< pendulum CoM; z above the ground, m
  Eigen::Vector2d zmp_ref = Eigen::Vector2d::Zero();       ///< ZMP reference (Eq. 2 and transfers), m
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();           ///< ZMP of the solved CoM by Eqs. 3/4, m
  FootPose left;                                           ///< left sole centre, m, rad
  FootPose right;                                          ///< right sole centre, m, rad
  Eigen::Vector3d pelvis = Eigen::Vector3d::Zero();        ///< pelvis point (between the hip joints), m
  Eigen::Vector3d torso = Eigen::Vector3d::Zero();         ///< torso centre (the model's torso body), m
  double torso_yaw = 0.0;                                  ///< torso heading, rad
  double torso_pitch = 0.0;                                ///< torso forward lean (GaitParams::torso_pitch), rad
  SupportPhase phase = SupportPhase::stand;
  Side support = Side::left;   ///< the support foot; meaningful in single support only
  int step = -1;               ///< index into footsteps().steps, -1 when standing or shifting at start
  double phase_start = 0.0;    ///< when the current phase began, s
  std::array<double, 12> joints{};  ///< llj1..llj6, rlj1..rlj6, rad (see leg_joint_names)
  /// Shoulder pitch laj1, raj1, rad: arm_pitch plus arm_swing times how far the opposite foot is
  /// ahead of the middle of the feet along the heading (each arm swings with the opposite leg).
  std::array<double, 2> arms{};
  bool reachable = true;       ///< both legs' IK targets were reachable
  bool within_limits = true;   ///< and inside the joint limits
};

/// The walk engine. Construct it, then ask for targets at any time in [0, end_time()] (later
/// times give the final stand). Planning happens lazily, one window per step.
class WalkEngine {
 public:
  /// Plans `steps` steps of `request` (plus a closing step) from a stand.
  /// Throws std::invalid_argument naming the problem for invalid params (GaitParams::validate),
  /// a request beyond the gait's limits, steps < 0 or bad options.
  WalkEngine(const GaitParams& params, const LegGeometry& geometry, const StepRequest& request, int steps,
             const WalkOptions& options = WalkOptions{});

  /// The targets at time t (s; negative t is treated as 0). Plans ahead when needed.
  [[nodiscard]] WalkTargets targets_at(double t);

  /// Changes the walk for the steps not planned yet: the steps that lift off before the end of
  /// the CoM planned so far (which runs up to the middle of the next single support after the
  /// latest targets_at time), plus `options().change_delay` step periods, stay as they are; then
  /// `steps` steps of `request` and a closing step follow. The CoM stays continuous in position;
  /// its ZMP deviates for one sample at the next replanning point, as the walk reacts to the new
  /// future (forward 0.06 -> turning 0.2 rad/step: 31 mm with change_delay 1, 11 mm with 2,
  /// 18 cm with 0). Returns false
  /// (and changes nothing) when the walk is already in its closing step or has ended. Throws
  /// std::invalid_argument for a request beyond the gait's limits or steps < 0.
  bool set_request(const StepRequest& request, int steps);

  /// The expected ZMP at time t (the reference of Eq. 2; use it for f_zmp), world, m.
  [[nodiscard]] Eigen::Vector2d expected_zmp(double t) const;

  /// Plans every window up to the end (targets_at does this lazily).
  void plan_all();

  /// The footstep plan.
  [[nodiscard]] const FootstepPlan& footsteps() const { return plan_; }
  /// The start of each double support that follows a step (for f_shake, Eq. 21-22), s.
  [[nodiscard]] std::vector<double> double_support_starts() const;
  /// The vertical feasibility of the gait (see the file comment).
  [[nodiscard]] const VerticalFeasibility& feasibility() const { return feasibility_; }
  /// Number of grid samples where g + cdd_z was below min_support_accel and got clamped so far.
  [[nodiscard]] int clamped_samples() const { return clamped_; }
  /// Pendulum CoM height above the ground minus c_z, m.
  [[nodiscard]] double pendulum_offset() const { return pendulum_offset_; }
  /// The model's whole-body CoM minus the pelvis point in the standing pose, in the heading
  /// frame (x forward, z up), m: a guide for x_f (head at zero, arms at arm_pitch, the torso
  /// leaning by torso_pitch; type 0 upright with the arms forward: about 0.02 m ahead).
  [[nodiscard]] const Eigen::Vector3d& model_com_offset() const { return model_com_offset_; }
  /// End of the plan (the robot stands from then on), s.
  [[nodiscard]] double end_time() const { return plan_.end_time; }
  /// The parameters, geometry and options in use.
  [[nodiscard]] const GaitParams& params() const { return params_; }
  [[nodiscard]] const LegGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const WalkOptions& options() const { return options_; }

 private:
  void plan_until(std::size_t index);
  void rebuild_grid();
  void solve_window();
  [[nodiscard]] double h_at(double t);
  [[nodiscard]] Eigen::Vector2d zmp_sample(std::size_t i);

  GaitParams params_;
  LegGeometry geometry_;
  WalkOptions options_;
  FootstepPlan plan_;
  VerticalFeasibility feasibility_;
  double pendulum_offset_ = 0.0;
  Eigen::Vector3d model_com_offset_ = Eigen::Vector3d::Zero();
  std::vector<std::size_t> boundaries_;  // replanning sample indices, last = final sample
  std::size_t next_boundary_ = 0;        // index into boundaries_ of the next window start
  std::size_t committed_ = 0;            // samples 0..committed_ - 1 are final
  std::vector<double> cx_, cy_;
  std::vector<double> hbuf_, pxbuf_, pybuf_, sxbuf_, sybuf_;
  PendulumScratch scratch_;
  int clamped_ = 0;
};

/// Solves both legs' IK for the torso pose of `targets` (torso, torso_yaw, torso_pitch) and its
/// feet, writing `joints`, `reachable` and `within_limits`. The walk engine calls it for every
/// target; feedback that moves the torso (feedback.hpp) calls it again.
void solve_legs(const LegGeometry& geometry, WalkTargets& targets);

/// The standing pose the walk starts from and ends in (for the runtime to go to before t = 0):
/// the targets at t = 0 of a plan of zero steps. Throws like the WalkEngine constructor.
[[nodiscard]] WalkTargets standing_pose(const GaitParams& params, const LegGeometry& geometry,
                                        const WalkOptions& options = WalkOptions{});

}  // namespace gs::agent::walk
