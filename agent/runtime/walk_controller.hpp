// The omnidirectional walk's controller: the one that every moving walk of the agent goes
// through, the walk to a target (goto_walk.hpp: `gaitswarm-agent goto`, the turning test, the
// walk_targets evaluations) and the walk trial (trial.hpp: Eq. 19-23's straight walk, the
// walk_forward evaluations).
//
// It holds one walk from a stand at a time (a WalkEngine of the gait) and, at the start of each
// of its steps, lets its course decide the steps not committed yet: keep them, re-plan them to
// another request (forward, lateral and turn per step within Ds, D_lat and S_theta, any
// combination of them), or close the walk (the robot stands after the closing step). Starting
// from the stand is the engine's start ramp; speeding up is limited here (`speedup`); turning in
// place, turning while walking, slowing down and stopping on a point are requests a course gives.
//
// What a course decides from:
//  - steady(): the measured position with the plan's heading plus the measured heading's offset
//    from the plan averaged over the last stride (the torso yaws to and fro within a stride, by
//    10 deg in a fast walk: steering from one cycle's heading would chase that sway);
//  - ahead(): that pose moved on by the plan's own motion until the steps the engine keeps on a
//    change are walked (predict_pose): a request takes effect a step or two later, and steering
//    from the pose now would turn again for a turn already under way.
//
// The courses: goto's (steer() toward via points and the target, facing a heading, stepping onto
// a point), a trial's fixed request (it keeps every step: the paper's trial, the plan bit for bit
// that of an engine built with the request), and a trial that holds its line (TrialOptions::
// hold_line: goto's steering toward a point ahead on the start line).
//
// Pure: no I/O. The caller reads the robot, sends the targets (WalkDriver) and owns the clock:
// every time here is walk time, s since the walk's t = 0.
#pragma once

#include <Eigen/Core>
#include <deque>
#include <optional>
#include <utility>

#include "agent/walk/footsteps.hpp"
#include "agent/walk/gait_params.hpp"
#include "agent/walk/leg_kinematics.hpp"
#include "agent/walk/types.hpp"
#include "agent/walk/walk_engine.hpp"

namespace gs::agent::runtime {

/// What a course decides at the start of a step.
struct StepDecision {
  enum class Kind {
    keep,     ///< the planned steps stay as they are
    request,  ///< the steps not committed become `request` (steps_ahead of them, then a closing step)
    close,    ///< the walk closes: the steps not committed become the closing step
  };
  Kind kind = Kind::keep;
  walk::StepRequest request;
  /// Whether the speed-up limit applies to this request's forward step (not to turning in place
  /// or stepping onto a point: they are slow by themselves).
  bool limit_speedup = true;

  [[nodiscard]] static StepDecision keep() { return {}; }
  [[nodiscard]] static StepDecision to(const walk::StepRequest& r, bool limit_speedup = true) {
    return {Kind::request, r, limit_speedup};
  }
  [[nodiscard]] static StepDecision close() { return {Kind::close, {}, true}; }
};

/// The walk controller (see the file comment).
class WalkController {
 public:
  /// `steps_ahead`: the steps of a request planned beyond the committed ones (>= 1); `speedup`:
  /// the forward step grows by at most this fraction of Ds from one taken request to the next
  /// (0: at once). Throws std::invalid_argument for a value out of range.
  WalkController(const walk::GaitParams& gait, const walk::LegGeometry& geometry, const walk::WalkOptions& timing,
                 int steps_ahead = 4, double speedup = 0.0);

  /// A new walk from the stand: `steps` steps of `request` and a closing step (steps 0: the walk
  /// closes at once, a stand). Throws std::invalid_argument when the engine rejects the gait or the request.
  void begin(const walk::StepRequest& request, int steps);
  /// The walk is over (the robot stands): no engine until the next begin().
  void end() { engine_.reset(); }
  [[nodiscard]] bool walking() const { return engine_.has_value(); }
  [[nodiscard]] int walks() const { return walks_; }

  /// The walk's engine (begin() first).
  [[nodiscard]] walk::WalkEngine& engine() { return *engine_; }
  [[nodiscard]] const walk::WalkEngine& engine() const { return *engine_; }
  [[nodiscard]] const walk::GaitParams& gait() const { return gait_; }
  /// The latest request the walk took (begin's, or a decision the engine accepted).
  [[nodiscard]] const walk::StepRequest& request() const { return request_; }
  /// The walk closes: no step is due any more.
  [[nodiscard]] bool closing() const { return closing_; }

  /// The plan at walk time `tw` (tw never decreases within a walk); `heading`, the measured torso
  /// heading when known (rad, world), goes into the stride's average offset from the plan's.
  const walk::WalkTargets& observe(double tw, std::optional<double> heading = std::nullopt);
  /// The plan of the latest observe().
  [[nodiscard]] const walk::WalkTargets& now() const { return now_; }
  /// The latest observe() began a step no course has decided yet, and the walk does not close:
  /// the course decides it in this cycle (or keeps it by doing nothing).
  [[nodiscard]] bool step_due() const { return due_; }
  /// The pose to steer from at the latest observe(): the measured position `xy` (world, m) with
  /// the plan's heading plus the stride's average offset of the measured heading from it (the
  /// plan's heading alone when no heading was given).
  [[nodiscard]] walk::Pose2 steady(const Eigen::Vector2d& xy) const;
  /// `from` moved on by the plan's motion until the steps the engine keeps on a change are walked.
  [[nodiscard]] walk::Pose2 ahead(const walk::Pose2& from) const;
  /// Applies the course's decision for the step due (a request within the speed-up limit when it
  /// asks for it). Returns whether the engine re-planned (false for keep, and for a request the
  /// walk can no longer take: it closes already). Throws std::invalid_argument for a request
  /// beyond the gait's limits.
  bool decide(const StepDecision& decision);

  /// The walk is over at walk time `tw` (the closing step done).
  [[nodiscard]] bool ended(double tw) const { return tw >= engine_->end_time(); }
  /// Steps of this walk lifted off by walk time `tw`.
  [[nodiscard]] int steps_lifted(double tw) const;

 private:
  walk::GaitParams gait_;
  walk::LegGeometry geometry_;
  walk::WalkOptions timing_;
  int steps_ahead_;
  double speedup_;
  std::optional<walk::WalkEngine> engine_;
  walk::StepRequest request_;
  walk::WalkTargets now_;
  double tw_ = 0.0;
  int last_step_ = -2;
  bool due_ = false, closing_ = false;
  int walks_ = 0;
  std::deque<std::pair<double, double>> yaw_offsets_;  // (walk time, measured minus planned heading)
};

}  // namespace gs::agent::runtime
