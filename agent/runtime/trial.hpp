// A walk trial (paper §3.2.2 and Alg. 3 lines 8-11): bring the robot to its start pose, stand
// still for a settle time, walk with the given gait for the trial time, and score the walk
// with the fitness of Eq. 19-23.
//
// A trial is a composition of the walk controller (walk_controller.hpp, goto's too: the paper's
// trial keeps every planned step of its request, a trial with hold_line steers each step), the
// walk driver (walk_driver.hpp: the placement, the joint side, the command lead and the commands
// in flight) and the walk's measurements as observers of its
// cycles (walk_measures.hpp: the ZMP of Eq. 20, x_f of Eq. 21, the plan's rate and model check;
// walk_diagnostics.hpp; the trace). f_dis needs ground truth: the server must send `mypos`
// (gaitswarm-sim --sense-mypos; rcssserver3d with its vision perceptor's SenseMyPos on). A fall
// ends the trial at once (Eq. 23's f_falling), so a falling gait costs little simulated time.
#pragma once
#include <array>

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "agent/runtime/fitness.hpp"
#include "agent/runtime/joint_control.hpp"
#include "agent/runtime/robot_link.hpp"
#include "agent/runtime/walk_diagnostics.hpp"
#include "agent/runtime/walk_driver.hpp"
#include "agent/walk/gait_params.hpp"
#include "agent/walk/walk_engine.hpp"

namespace gs::agent::runtime {

/// One small difference put into one cycle of the walk, to measure whether the closed loop
/// forgets it or grows it into another walk (scripts/experiments/walk-divergence.py runs a trial with and
/// without it and compares the traces). None by default.
struct Nudge {
  enum class Kind {
    none,
    command,  ///< every hinge velocity sent in that cycle times (1 + size): a last-digit difference
    gyro,     ///< size rad/s added to the roll and pitch rates of the next perception's GYR
    clock,    ///< from that cycle on the walk's clock reads size s ahead (what an odd 0.03 s step of
              ///< the server's `now` did to a walk timed by it)
  };
  Kind kind = Kind::none;
  double size = 0.0;
  double at = 1.0;  ///< walk time of the cycle, s
  /// Parses "command:1e-12@1.5", "gyro:0.01deg@2" (deg: deg/s, as the GYR perceptor prints) or
  /// "clock:0.01@2";
  /// throws std::invalid_argument naming what is wrong.
  static Nudge parse(const std::string& text);
};

/// One cycle of a trial's trace (TrialOptions::keep_trace), SI units.
struct TraceSample {
  double t = 0.0;                    ///< walk time, s
  std::array<double, 12> target{};   ///< leg targets meant for this instant (sent `lead` earlier)
  std::array<double, 12> measured{}; ///< leg angles measured
  double pitch = 0.0, roll = 0.0;    ///< torso attitude, rad
  Eigen::Vector2d zmp_expected = Eigen::Vector2d::Zero();  ///< levelled torso frame, m
  Eigen::Vector2d zmp_measured = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector2d com_error = Eigen::Vector2d::Zero();     ///< measured minus planned CoM over the stance sole, m
  int phase = 0;                     ///< 0 stand, 1 double support, 2 single support
};

/// A trial that holds its line (TrialOptions::hold_line): the walk controller's course steers, at
/// the start of every step, toward the point `lookahead` ahead of the robot on the line through
/// the start (the torso after the settle) along start_heading, with goto's rule (steer(): turn
/// turn_gain of the bearing error per step, up to S_theta; forward the request's, times the
/// cosine of that error). A drawn start heading (Perturbation::heading) starts the robot off that
/// line's direction; a plain trial walks on where it points.
struct LineHold {
  double lookahead = 1.0;   ///< m, [0.2, 20]
  double turn_gain = 0.15;  ///< (0, 1] (goto's SteerOptions::turn_gain)
};

/// How a trial runs: where it starts and how its joints are driven (WalkSetup), and the walk.
struct TrialOptions : WalkSetup {
  double duration = 10.0;  ///< walking time, s (the paper's 10 s)
  /// The walk per step; a forward of NaN means "the gait's own step length Ds". The walk
  /// controller (walk_controller.hpp) walks it: the paper's trial keeps every planned step.
  walk::StepRequest request{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  /// When set, the walk holds its start line instead (a forward request only: lateral and turn 0).
  /// Needs the torso's heading from ground truth (`myorien`).
  std::optional<LineHold> hold_line;
  Perturbation perturb;         ///< seeded perturbations (none by default)
  Nudge nudge;                  ///< one small difference in one cycle (none by default)
  bool keep_trace = false;      ///< keep every walk cycle in TrialResult::trace
  /// Called with the robot after every perception of the walk (before the reply), when set.
  std::function<void(const RobotLink&, double walk_time)> observer;
  /// Called once before the walk, when set, with its footstep plan (the walk's own frame: x
  /// forward at the start, origin midway between the starting feet), the ground-truth torso
  /// (x, y) on the field after the settle, m, and the start heading, rad.
  std::function<void(const walk::FootstepPlan&, const Eigen::Vector2d& start, double heading)> on_plan;
  FitnessOptions fitness;

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// What a trial found.
struct TrialResult {
  FitnessTerms terms;
  double speed = 0.0;     ///< f_dis over the time walked, m/s
  double walked = 0.0;    ///< time walked (less than the duration after a fall), s
  int steps = 0;          ///< steps started during the walk
  long cycles = 0;        ///< server cycles the whole trial took (placing, settling, walking)
  bool fell = false;
  bool feasible = true;   ///< the gait's vertical CoM keeps g + cdd_z > 0 (see walk_engine.hpp)
  double plan_speed = 0.0;  ///< largest planned leg joint rate / max speed (above 1: the motors cannot follow)
  double plan_outside = 0.0;   ///< fraction of walk cycles whose planned leg targets are out of reach or limits
  double plan_zmp_miss = 0.0;  ///< the plan's worst |ZMP of the solved CoM - reference| over the walk, m
  std::string infeasible_reason;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  ///< ground-truth torso (x, y) at the start, m
  Eigen::Vector2d end = Eigen::Vector2d::Zero();    ///< and at the end
  /// The end's distance from the line through the start along start_heading, + to the left, m.
  double line_offset = 0.0;
  std::string error;      ///< non-empty when the trial could not run (bad gait, lost server)
  double server_clock = 0.0;   ///< the server's `now` when the walk began, s (its origin shows here)
  long clock_irregular = 0;    ///< steps of the server's `now` off the 20 ms grid during the trial (counted, not used)
  std::vector<double> x_f;  ///< Eq. 21 at each double-support start of the walk, m (f_shake counts those off th)
  WalkDiagnostics diagnostics;     ///< what limits the walk (walk_diagnostics.hpp)
  std::vector<TraceSample> trace;  ///< every walk cycle when TrialOptions::keep_trace
};

/// Places the robot as a trial does (place_robot: at `placement`'s start pose, settled), then
/// holds the gait's standing pose for `seconds` of simulated time (0: until `each_cycle` returns
/// false), calling `each_cycle` (when set) after every perception. Returns whether the robot is
/// still standing at the end. Throws std::runtime_error when the gait is rejected or the robot
/// cannot be placed, net::NetError when the server is lost.
bool stand_still(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait, const WalkSetup& placement,
                 double seconds, const std::function<bool(const RobotLink&)>& each_cycle = {});

/// Runs one trial on an open session. `trainer` may be null (then `beam` places the robot).
/// A gait the walk engine rejects gives a result with `error` set and the fall penalty as F; a
/// server that is lost or silent throws net::NetError (the session is unusable afterwards).
[[nodiscard]] TrialResult run_trial(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait,
                                    const TrialOptions& options);

}  // namespace gs::agent::runtime
