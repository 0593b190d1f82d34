// `gaitswarm-agent trial --publish FILE [--pace R]`: what a watching program (gaitswarm-view
// --gait) needs beyond the trial's result, as JSON lines appended to FILE while the trial runs:
//
//   {"type":"plan","trial":N,"sim_time":T,"steps":[{"foot":"left"|"right","x":..,"y":..,
//    "yaw":..,"land":T},..]}         once per trial, before the walk: the footstep plan on the
//                                    field (world frame, m, rad), each step's landing in sim time
//   {"type":"tick","trial":N,"sim_time":T,"walk_time":W,"step":K}
//                                    every few cycles of the walk: the server's clock, the walk's
//                                    own clock and the index of the step under way (-1: none)
//
// Each line is written whole and flushed, so a reader that takes whole lines only never sees half
// of one. The pacing holds the walk to R times real time in sync mode, where the server would
// otherwise step as fast as the agent answers (a person watches at R = 1).
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <fstream>
#include <optional>
#include <string>

#include "agent/walk/footsteps.hpp"

namespace gs::agent {

/// The plan line of trial `trial`: `plan`'s landing poses moved from the walk's frame onto the
/// field by the start pose (`start`, m; `heading`, rad) and its landing times by `sim_time0`, the
/// server's clock when the walk's time was 0. NOTE: the walk's origin is midway between the
/// starting feet, the start the torso's ground truth above it (within a few cm).
[[nodiscard]] std::string plan_line(int trial, const walk::FootstepPlan& plan, const Eigen::Vector2d& start,
                                    double heading, double sim_time0);

/// Writes the lines to a file and paces the walk.
class Publisher {
 public:
  /// Appends to `path` (throws std::runtime_error when it cannot be opened); `pace` > 0 holds the
  /// walk to that many times real time, 0 lets it run free.
  Publisher(const std::string& path, double pace);

  /// Starts trial `trial` (numbered from 1).
  void begin_trial(int trial) { trial_ = trial; paced_from_.reset(); }
  /// Writes the plan line (see plan_line).
  void plan(const walk::FootstepPlan& plan, const Eigen::Vector2d& start, double heading, double sim_time);
  /// One walk cycle: a tick line every 5 cycles, then waits as the pace asks.
  void cycle(double sim_time, double walk_time, int step);

 private:
  void write(const std::string& line);

  std::ofstream out_;
  double pace_;
  int trial_ = 0;
  long cycles_ = 0;
  std::optional<std::chrono::steady_clock::time_point> paced_from_;
  double paced_walk0_ = 0.0;
};

}  // namespace gs::agent
