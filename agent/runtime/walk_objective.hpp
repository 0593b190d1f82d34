// The walk fitness as an optimizer objective: a particle's position (values of the optimized
// gait parameters) becomes a gait, a walk trial runs on the simulator, and the minimised fitness
// is -F (Eq. 23; the swarm core minimises). One objective holds one session with the server for
// all its evaluations, so hundreds of trials run on one connection.
//
// NOTE: between two evaluations the particle waits for its swarm (the LocalPool); meanwhile a
// background thread keeps answering the server each cycle (every motor still, then (syn)), so
// that a server in sync mode neither waits for this robot nor drops it as silent.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <thread>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "agent/runtime/goto_walk.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"
#include "agent/runtime/trial.hpp"
#include "agent/walk/gait_params.hpp"
#include "proto/cluster_messages.hpp"

namespace gs::agent::runtime {

/// A target point of a walk-to-target evaluation, from the trial's start pose.
struct TargetPoint {
  double distance = 0.0;  ///< m
  double bearing = 0.0;   ///< from the start heading, rad, + to the left
  /// Points walked through on the way (a curved path), each (distance m, bearing rad) from the
  /// start pose as the target is.
  std::vector<std::pair<double, double>> via;
};

/// Seeded placement of an evaluation's target points: walk w (its index within the evaluation)
/// turns its whole course (target and via points) about the start by a bearing drawn uniformly in
/// +-bearing and scales it by (1 + delta / distance), delta drawn uniformly in +-distance, both from
/// seed + w, so that every position is scored on the same placements and no single placement wins.
struct TargetPlacement {
  std::uint64_t seed = 1;
  double distance = 0.0;  ///< m, 0: the target's own distance
  double bearing = 0.0;   ///< rad, 0: the target's own bearing
  [[nodiscard]] bool active() const { return distance > 0.0 || bearing > 0.0; }
};

/// Target `p` as walk `walk_index` of an evaluation places it (the same index, the same draw); `p`
/// itself when the placement is not active. The turned and scaled course keeps its shape: every
/// point's bearing moves by the same angle and every distance by the same factor.
[[nodiscard]] TargetPoint placed_target(const TargetPoint& p, const TargetPlacement& placement, std::uint64_t walk_index);

/// What a walk objective needs besides the server address.
struct WalkObjectiveConfig {
  std::vector<std::string> names;  ///< gait parameter names, one per position coordinate
  walk::GaitParams base;           ///< values of the parameters that are not optimized
  TrialOptions trial;              ///< how each trial runs
  int repeats = 1;                 ///< trials per evaluation; F is their mean
  /// When not empty, an evaluation walks to each of these points instead of the straight trial
  /// (paper §4.3's target points; goto_walk.hpp), each from the trial's start pose after its
  /// settle time, and F is the mean target_score (fitness.hpp) in m/s.
  std::vector<TargetPoint> targets;
  double target_time = 15.0;       ///< the time allowed per target, s
  SteerOptions steer;              ///< how the walk to a target steers
  /// When set, each walk must end standing within this distance of its target (goto's
  /// stop_radius) to count as reached, and its time is until it stands there.
  std::optional<double> stop_radius;
  TargetPlacement placement;       ///< seeded placements of the targets (none by default)
};

/// Reads the run config's "objective_config" object: {"gait": PRESET-NAME | FILE | {gait json},
/// "trial": {"duration": 10, "settle": 2, "x": -10, "y": 0, "heading_deg": 0, "forward": Ds,
/// "lateral": 0, "turn_deg": 0, "gamma1": ..., "gamma2": ..., "gamma3": ..., "shake_threshold": ...,
/// "shake_penalty": ..., "fall_penalty": ..., "infeasible_penalty": 0, "overspeed_penalty": 0,
/// "overspeed_limit": 1.2, "kp", "start_hold", "start_shift", "ramp_steps" (when given they replace the gait's own),
/// "hold_line": false | true | {"lookahead": 1, "turn_gain": 0.15} (the straight trial steers to hold
/// its start line: TrialOptions::hold_line), "repeats": 1, "perturb": {"seed": 0, "heading_deg": 0, "delay": 0, "jolt": 0,
/// "jolt_length": 0.1}, "targets": [{"distance": m, "bearing_deg": deg,
/// "via": [{"distance", "bearing_deg"}, ...]}, ...], "target_time": 15, "stop_radius": m,
/// "placement": {"seed": 1, "distance": m, "bearing_deg": deg} (TargetPlacement),
/// "steer": {"turn_gain", "lateral_range", "arrive_radius", "min_forward", "slow_time", "slow_min"}}}; every key is
/// optional. With repeats R > 1 every evaluation runs R
/// trials, trial r with perturbation seed `seed + r` (the same R draws for every position, so
/// that positions are compared on the same perturbations), and scores their mean F. With
/// "targets" an evaluation walks to each target point instead (through its via points, when
/// given), each R times, walk r of target i with perturbation seed `seed + r * targets + i` (the
/// start disturbances only: a jolt or clock step is refused), and F is the mean target_score over
/// all of them. Throws std::invalid_argument naming the key when a value is bad or unknown.
[[nodiscard]] WalkObjectiveConfig walk_objective_config(const std::vector<std::string>& names,
                                                        const nlohmann::json& objective_config);

/// A walk objective bound to one server session.
class WalkObjective {
 public:
  /// Connects (session, and the trainer on `monitor_port` unless it is 0). Throws net::NetError
  /// when the server cannot be reached.
  WalkObjective(const SessionOptions& session, unsigned short monitor_port, WalkObjectiveConfig config);
  ~WalkObjective();

  /// Runs the evaluation's trials with the gait at `position` and returns -F (their mean F). A
  /// position the walk engine rejects scores the fall penalty (F = -f_falling). Throws
  /// net::NetError when the server is lost.
  [[nodiscard]] double operator()(std::span<const double> position);

  /// The last trial's full result (of a walk to targets: F their mean score, speed the mean
  /// distance made good per second walked, walked the total, fell when any walk fell).
  [[nodiscard]] const TrialResult& last() const { return last_; }
  /// The F of each trial of the last evaluation.
  [[nodiscard]] const std::vector<double>& last_scores() const { return scores_; }
  /// The last evaluation's figures for the optimizer's records (proto::Measures): "speed", the mean
  /// over its trials of each trial's speed (f_dis over the time walked, m/s; of a walk to targets,
  /// distance made good per second), and "falls", the trials that fell.
  [[nodiscard]] const proto::Measures& last_measures() const { return measures_; }

  /// The gait a position stands for (the base with the optimized values set).
  [[nodiscard]] walk::GaitParams gait_at(std::span<const double> position) const;

  /// The uniform number and side the server gave the robot (read while no idle thread runs: when
  /// connected, and after each trial until known); empty until the server has said.
  [[nodiscard]] std::optional<int> unum() const { return unum_; }
  [[nodiscard]] std::optional<proto::Side> side() const { return side_; }
  /// What the server sent that the agent worked around, as of the end of the last evaluation.
  [[nodiscard]] const ServerNotes& notes() const { return notes_; }

 private:
  void start_idling();
  void stop_idling();
  double run_trials(const walk::GaitParams& gait);  // the mean F of the evaluation's trials
  TrialResult walk_to_targets(const walk::GaitParams& gait);

  WalkObjectiveConfig config_;
  std::unique_ptr<AgentSession> session_;
  std::unique_ptr<Trainer> trainer_;
  TrialResult last_;
  std::vector<double> scores_;
  proto::Measures measures_;
  std::thread idler_;
  std::atomic<bool> idle_{false};
  std::exception_ptr idle_error_;
  std::optional<int> unum_;
  std::optional<proto::Side> side_;
  ServerNotes notes_;
};

}  // namespace gs::agent::runtime
