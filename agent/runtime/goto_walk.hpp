// Walk to a target point (paper §4.3: the omnidirectional walk's behaviour, Table 3's turning
// test): place the robot at a start pose, then walk with the walk engine and, at the start of
// every step, change the steps not yet committed to the request the steering rule gives
// (goto_steer.hpp: turn up to S_theta per step, lateral steps up to D_lat, forward up to Ds),
// until the torso is within the arrival radius; the walk then closes and the robot stands.
// A course: with via points the walk aims at each in turn and passes it without slowing or
// stopping (the next one is aimed at once the torso, or the pose its committed steps lead to,
// is within via_radius of it); it closes at the target, the last point.
//
// Pose: the torso's (x, y) and heading from ground truth (`mypos` and `myorien`: gaitswarm-sim
// --sense-mypos, or rcssserver3d with SenseMyPos/SenseMyOrien on). World frame, SI units.
// The time reported is the time from the first step's plan start (the walk's t = 0) to the
// first cycle with the torso within the arrival radius. If the walk closes before the target is
// reached (the closing step already planned), a new walk starts from the stand.
//
// With `perturb` the start heading and the settle take the seeded draws and the GYR its noise,
// as in a perturbed trial (the heading reported as start_bearing is the one walked from).
//
// The walk is the trial's: the same walk controller (walk_controller.hpp: one walk from a stand at
// a time, each step re-planned by this course, the speed-up limit, the pose to steer from) and the
// same walk driver (walk_driver.hpp: the placement, the targets one command latency ahead with the
// gait's feedback, the gait's joint gain and start timing), so a gait walks here as it was optimized.
//
// x_f of Eq. 21 (the measured CoM ahead of the feet centre at each double-support start, in
// the levelled torso frame) is recorded along the way, as the walk trial does (trial.hpp).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "agent/runtime/goto_steer.hpp"
#include "agent/runtime/robot_link.hpp"
#include "agent/runtime/walk_driver.hpp"
#include "agent/walk/gait_params.hpp"
#include "agent/walk/walk_engine.hpp"

namespace gs::agent::runtime {

/// How a walk to a target runs: where it starts and how its joints are driven (WalkSetup, as in
/// a walk trial), the target and the steering.
struct GotoOptions : WalkSetup {
  GotoOptions() { start_x = -7.5; }
  Eigen::Vector2d target{7.5, 0.0};  ///< world (x, y), m
  /// Points walked through, in order, before the target (world x, y, m): a course.
  std::vector<Eigen::Vector2d> via;
  /// A via point is passed once the torso, or the pose the committed steps lead to, comes this
  /// close, m. NOTE: the walk steers to the point it aims at with turn_gain of the bearing error
  /// per step, so it turns late and swings wide of a corner; aiming at the next point earlier
  /// evens that out: the shipped omni gait on the 4 m square (scripts/experiments/waypoint-course.py,
  /// one seeded walk each) strayed 0.61 m from it at 0.3, 0.44 m at 0.5 and at 0.7.
  double via_radius = 0.5;
  /// A via point where the course turns by more than this is a corner: the walk slows down over
  /// its last corner_slow_time s at full speed before it, as before the target, rad.
  double corner_angle = 50.0 * std::numbers::pi / 180.0;
  double corner_slow_time = 1.4;  ///< s (0: no slowing into corners)
  double corner_min = 0.5;        ///< the slowest forward step into a corner, fraction of Ds (0, 1]
  /// The forward step grows by at most this fraction of Ds from one step's request to the next
  /// (0: at once), so the walk speeds up again gently after a corner or a turn. NOTE: measured on
  /// the 4 m square (scripts/experiments/waypoint-course.py, the omni gait): with none, 1 of 10
  /// walks fell 3.5 s after the third corner, accelerating while still turning; at 0.1, 1 of 20
  /// (the same place); at 0.05, none of 30 (0.75 m/s instead of 0.78; Table 3's 90 deg 0.868
  /// m/s instead of 0.879, 25 of 25 reached either way).
  double speedup = 0.05;
  /// When set: at the target the robot turns in place to face this heading (world, rad), in a
  /// walk of turning steps (up to S_theta each, face_gain of the heading error), until it stands
  /// within face_tolerance of it. A target at the start point makes it a turn on the spot.
  std::optional<double> face;
  /// When set: the walk ends standing within this distance of the target, m: if the walk closed
  /// farther away (the closing step carries the torso on, or short), small steps from the stand
  /// (within half of Ds and D_lat, turning to `face` too when that is set) walk it back onto it.
  std::optional<double> stop_radius;
  double face_gain = 0.8;                                  ///< fraction of the heading error turned per step (0, 1]
  double face_tolerance = 5.0 * std::numbers::pi / 180.0;  ///< rad
  double max_time = 120.0;           ///< give up after this much walking, s
  int steps_ahead = 4;               ///< steps of each request planned beyond the committed ones
  SteerOptions steer;
  /// Seeded start disturbances (a drawn start heading and extra standing, GYR noise every walk
  /// cycle), as a trial has them; the jolt and the clock step are a trial's only.
  Perturbation perturb;

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// One cycle of the walk.
struct GotoSample {
  double t = 0.0;                                 ///< s since the walk started
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();   ///< torso, world, m
  double heading = 0.0;                           ///< torso heading, rad
  double distance = 0.0;                          ///< to the point walked to (the next via point or the target), m
  int leg = 0;                                    ///< which point is walked to: 0..via.size() (via.size(): the target)
  walk::StepRequest request;                      ///< the latest request given to the walk
};

/// What the walk did.
struct GotoResult {
  bool reached = false;    ///< the torso came within the arrival radius
  bool fell = false;
  double time = 0.0;       ///< walk start to arrival, s (the walking time when not reached)
  double walked = 0.0;     ///< walk start to the end (the stand after the closing step), s
  double start_distance = 0.0;  ///< from the start to the target (with via points: to the first), m
  double start_bearing = 0.0;   ///< the target's (the first via point's) bearing from the start heading, rad
  double course_length = 0.0;   ///< the course's legs from the start through the via points to the target, m
  double path_length = 0.0;     ///< the torso's path (in moves of 25 cm or more, so the sway does not count), m
  int steps = 0;                ///< steps started
  int walks = 0;                ///< walks started (more than 1 when one closed short of the target)
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  std::vector<GotoSample> path;  ///< one sample per cycle
  std::vector<double> x_f;       ///< Eq. 21 at each double-support start, m
  std::vector<double> via_times;  ///< when each via point was passed, s since the walk started
  bool faced = false;           ///< with GotoOptions::face: it stood within face_tolerance of that heading
  bool stopped = false;         ///< with GotoOptions::stop_radius: it stood within that distance of the target
  double end_heading = 0.0;     ///< the torso's heading at the end, rad
  double end_distance = 0.0;    ///< the torso's distance from the target at the end (standing), m
  /// The largest distance of the torso from the course (the straight legs from the start through
  /// the via points to the target) over the walk, m: how far it strayed.
  double deviation = 0.0;
  std::string error;             ///< non-empty when the walk could not run (bad gait, no ground truth)

  /// course_length (without via points: start_distance) over time when reached, else 0, m/s.
  [[nodiscard]] double speed() const { return reached && time > 0.0 ? course_length / time : 0.0; }
};

/// Places the robot (trainer's reset or move when `trainer` is set, else beam), lets it settle
/// and walks it to the target. `each_sample` (when set) sees every cycle's sample as it comes.
/// A gait the walk engine rejects gives a result with `error` set; a lost or silent server
/// throws net::NetError.
[[nodiscard]] GotoResult walk_to(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait,
                                 const GotoOptions& options,
                                 const std::function<void(const GotoSample&)>& each_sample = {});

}  // namespace gs::agent::runtime
