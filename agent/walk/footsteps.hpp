// Footstep plans: where each foot lands and when, for a walk request that starts and stops
// from a stand. All poses are sole centres on the ground, in the walk's world frame (x forward
// at the start, y left, z up, origin midway between the starting feet); times in s from the
// start of the plan.
//
// Timeline: stand [0, start_hold), ZMP shift onto the first support foot [start_hold, lift_0),
// then each step k: single support [lift_k, land_k = lift_k + Ts) and double support
// [land_k, lift_{k+1} = land_k + Td). After the last step (a closing step that puts the feet
// side by side) the ZMP shifts back to the middle in [land_last, stop_end) and the robot
// stands until end_time.
#pragma once

#include <vector>

#include "agent/walk/gait_params.hpp"
#include "agent/walk/types.hpp"

namespace gs::agent::walk {

/// What the walk should do per step: body motion in the body's own frame.
struct StepRequest {
  double forward = 0.0;  ///< m per step, |forward| <= Ds
  double lateral = 0.0;  ///< m per step, + to the left, |lateral| <= D_lat
  double turn = 0.0;     ///< rad per step, + counter-clockwise, |turn| <= S_theta
};

/// Throws std::invalid_argument naming the field, its value and the allowed range when a
/// request exceeds the gait's limits (Ds, D_lat, S_theta) or is not finite.
void check_request(const StepRequest& request, const GaitParams& params);

/// Durations of the start and stop phases, s.
struct PlanTiming {
  double start_hold = 0.5;   ///< standing still before the ZMP starts to move
  double start_shift = 0.3;  ///< ZMP from the middle of the feet onto the first support foot
  double stop_shift = 0.3;   ///< ZMP from the last support foot back to the middle
  double stop_hold = 0.6;    ///< standing still at the end (the CoM settles)
  /// The first steps from a stand grow linearly to the request: step k (0-based) moves the body by
  /// (k + 1) / (ramp_steps + 1) of it, for k < ramp_steps (0: every step is the full request).
  int ramp_steps = 0;
};

/// One step: a single support phase on `support` while `swing` moves `from` -> `to`, then the
/// double support that follows.
struct Footstep {
  Side swing = Side::left;  ///< the foot that moves
  Pose2 support;            ///< the supporting foot
  Pose2 from;               ///< the swing foot at lift-off
  Pose2 to;                 ///< the swing foot at landing
  double lift = 0.0;        ///< start of single support, s
  double land = 0.0;        ///< end of single support (= lift + Ts), start of double support, s
  double next = 0.0;        ///< end of the double support (next lift-off, or stop_end), s
  bool closing = false;     ///< the last step, which sets the feet side by side
};

/// A whole walk from a stand to a stand.
struct FootstepPlan {
  Pose2 left0;                 ///< left foot at the start
  Pose2 right0;                ///< right foot at the start
  std::vector<Footstep> steps; ///< in time order; empty for a plan that only stands
  double start_hold_end = 0.0; ///< when the ZMP starts to move, s
  double stop_end = 0.0;       ///< when the ZMP is back in the middle, s
  double end_time = 0.0;       ///< end of the plan, s

  /// The index of the step whose [lift, next) holds t, or -1 before the first lift-off and
  /// after the last step's double support.
  [[nodiscard]] int step_at(double t) const;
  /// The feet at the end of the plan (after the last step).
  [[nodiscard]] Pose2 final_foot(Side side) const;
};

/// Plans `steps` steps of `request` from a stand with the feet at start ⊕ (0, ±Dw/2), plus one
/// closing step that sets the swing foot beside the support foot at width Dw (no steps at all
/// when steps == 0: the plan only stands).
///
/// Per step the body moves by the request; the foot on the side of the motion leads: for a
/// lateral request the leading foot steps 2*lateral outwards and the other closes to width Dw;
/// for a turn the leading foot opens by 2*turn and the other closes parallel. The first foot to
/// swing is the leading one (left for lateral > 0, else for turn >= 0 when lateral == 0).
/// Throws std::invalid_argument for a bad request (check_request) or steps < 0.
[[nodiscard]] FootstepPlan plan_footsteps(const GaitParams& params, const StepRequest& request, int steps,
                                          const PlanTiming& timing = PlanTiming{}, const Pose2& start = Pose2{});

/// Replaces the steps of `plan` from index `keep` on by `steps` steps of `request` plus a closing
/// step, continuing from where the kept steps leave the feet (the next foot swings at the end of
/// the last kept step's double support). keep = 0 replans from the stand. Throws
/// std::invalid_argument for a bad request, steps < 0, or keep beyond the plan or including its
/// closing step.
void replan_footsteps(FootstepPlan& plan, const GaitParams& params, const StepRequest& request, std::size_t keep,
                      int steps, const PlanTiming& timing = PlanTiming{});

}  // namespace gs::agent::walk
