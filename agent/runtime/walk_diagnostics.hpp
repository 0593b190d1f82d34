// What limits a walk, measured during a trial: how well each leg joint follows its target,
// whether the IK could reach the targets, how the measured ZMP and the torso attitude compare
// with the plan, how much the stance foot slips, and how often the joint commands hit the
// motors' speed limit. The trial feeds a DiagnosticsRecorder once per cycle; `finish()` gives
// the summary that the trial result and `gaitswarm-agent trial --json` carry.
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gs::agent::runtime {

/// How one leg joint followed its targets over a walk.
struct JointTracking {
  std::string name;         ///< perceptor name, e.g. "llj4"
  double rms = 0.0;         ///< RMS of measured minus the target meant for that instant, rad
  double max = 0.0;         ///< largest |measured - target|, rad
  double mean = 0.0;        ///< mean signed error (measured - target), rad
  double saturated = 0.0;   ///< share of the cycles whose command hit the max joint speed
  double clamped = 0.0;     ///< share of the cycles whose target lay outside the joint limits
  double peak_rate = 0.0;   ///< largest |target rate| asked for, rad/s (the motor's limit: 6.14)
};

/// The summary of one walk.
struct WalkDiagnostics {
  int cycles = 0;                         ///< walk cycles recorded
  std::array<JointTracking, 12> joints;   ///< llj1..llj6, rlj1..rlj6
  double tracking_rms = 0.0;              ///< RMS over every leg joint, rad
  int unreachable = 0;                    ///< cycles with an IK target the legs cannot reach
  int out_of_limits = 0;                  ///< cycles with an IK target outside some joint's limits
  double zmp_rms_x = 0.0;                 ///< RMS of measured minus expected ZMP, forward, m
  double zmp_rms_y = 0.0;                 ///< and sideways, m
  double zmp_mean_x = 0.0;                ///< mean forward ZMP error, m (+: the CoP is ahead of the plan)
  int zmp_samples = 0;                    ///< cycles with a measured ZMP (some foot loaded)
  double flight = 0.0;                    ///< share of the cycles with no foot loaded
  double pitch_mean = 0.0;                ///< torso pitch (IMU), rad, + forward
  double pitch_rms = 0.0;                 ///< RMS of the pitch about the planned lean, rad
  double pitch_max = 0.0;                 ///< largest |pitch - planned lean|, rad
  double roll_rms = 0.0;                  ///< RMS of the roll, rad
  double roll_max = 0.0;                  ///< largest |roll|, rad
  double slip_per_step = 0.0;             ///< mean drift of the stance sole in the world over a single support, m
  int slip_steps = 0;                     ///< single supports with ground truth at two or more instants
  double speed_planned = 0.0;             ///< the plan's own speed, forward step / (Ts + Td), m/s
};

/// Accumulates a walk's measurements cycle by cycle.
class DiagnosticsRecorder {
 public:
  /// @param names the 12 leg joints' names, llj1..rlj6.
  explicit DiagnosticsRecorder(const std::array<std::string, 12>& names);

  /// One cycle: the measured leg angles, the targets meant for this instant (rad), and the
  /// command's saturation and clamping per joint.
  void track(const std::array<double, 12>& measured, const std::array<double, 12>& target,
             const std::array<bool, 12>& saturated, const std::array<bool, 12>& clamped);
  /// The rate of the targets sent this cycle, rad/s.
  void rates(const std::array<double, 12>& rate);
  /// Whether this cycle's IK targets were reachable and within the joint limits.
  void reach(bool reachable, bool within_limits);
  /// The measured and expected ZMP (same frame), or nothing when no foot is loaded.
  void zmp(const std::optional<Eigen::Vector2d>& measured, const Eigen::Vector2d& expected);
  /// The torso attitude (rad) against the planned lean.
  void attitude(double pitch, double roll, double planned_pitch);
  /// A ground-truth estimate of the stance sole's world position during single support `step`
  /// (call it on the cycles with fresh ground truth).
  void stance(int step, const Eigen::Vector2d& sole_world);
  /// The summary; `speed_planned` is copied in.
  [[nodiscard]] WalkDiagnostics finish(double speed_planned) const;

 private:
  std::array<std::string, 12> names_;
  int cycles_ = 0, rate_cycles_ = 0, reach_cycles_ = 0;
  std::array<double, 12> sum_sq_{}, sum_{}, max_{}, peak_rate_{};
  std::array<int, 12> saturated_{}, clamped_{};
  int unreachable_ = 0, out_of_limits_ = 0;
  double zmp_sq_x_ = 0, zmp_sq_y_ = 0, zmp_sum_x_ = 0;
  int zmp_n_ = 0, zmp_cycles_ = 0, flight_ = 0;
  double pitch_sum_ = 0, pitch_sq_ = 0, pitch_max_ = 0, roll_sq_ = 0, roll_max_ = 0;
  int attitude_n_ = 0;
  int stance_step_ = -1;
  Eigen::Vector2d stance_first_ = Eigen::Vector2d::Zero(), stance_last_ = Eigen::Vector2d::Zero();
  int stance_samples_ = 0;
  double slip_sum_ = 0;
  int slip_steps_ = 0;
  void close_stance();
};

/// The summary as JSON: {"cycles", "tracking_rms_deg", "joints": {"llj1": {"rms_deg", "max_deg",
/// "mean_deg", "saturated", "clamped", "peak_rate"}, ...}, "unreachable", "out_of_limits",
/// "zmp_rms_x", "zmp_rms_y", "zmp_mean_x", "zmp_samples", "flight", "pitch_mean_deg",
/// "pitch_rms_deg", "pitch_max_deg", "roll_rms_deg", "roll_max_deg", "slip_per_step",
/// "slip_steps", "speed_planned"} (angles in degrees for reading, lengths in m).
[[nodiscard]] nlohmann::json to_json(const WalkDiagnostics& d);

}  // namespace gs::agent::runtime
