#include "agent/runtime/walk_diagnostics.hpp"
#include "common/units.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

namespace gs::agent::runtime {
namespace {

double rms(double sum_sq, int n) { return n > 0 ? std::sqrt(sum_sq / n) : 0.0; }
double share(int count, int n) { return n > 0 ? static_cast<double>(count) / n : 0.0; }
constexpr double to_deg = units::per_rad;

}  // namespace

DiagnosticsRecorder::DiagnosticsRecorder(const std::array<std::string, 12>& names) : names_(names) {}

void DiagnosticsRecorder::track(const std::array<double, 12>& measured, const std::array<double, 12>& target,
                                const std::array<bool, 12>& saturated, const std::array<bool, 12>& clamped) {
  for (std::size_t i = 0; i < 12; ++i) {
    const double e = measured[i] - target[i];
    sum_[i] += e;
    sum_sq_[i] += e * e;
    max_[i] = std::max(max_[i], std::abs(e));
    saturated_[i] += saturated[i] ? 1 : 0;
    clamped_[i] += clamped[i] ? 1 : 0;
  }
  ++cycles_;
}

void DiagnosticsRecorder::rates(const std::array<double, 12>& rate) {
  for (std::size_t i = 0; i < 12; ++i) peak_rate_[i] = std::max(peak_rate_[i], std::abs(rate[i]));
  ++rate_cycles_;
}

void DiagnosticsRecorder::reach(bool reachable, bool within_limits) {
  unreachable_ += reachable ? 0 : 1;
  out_of_limits_ += within_limits ? 0 : 1;
  ++reach_cycles_;
}

void DiagnosticsRecorder::zmp(const std::optional<Eigen::Vector2d>& measured, const Eigen::Vector2d& expected) {
  ++zmp_cycles_;
  if (!measured) {
    ++flight_;
    return;
  }
  const Eigen::Vector2d e = *measured - expected;
  zmp_sq_x_ += e.x() * e.x();
  zmp_sq_y_ += e.y() * e.y();
  zmp_sum_x_ += e.x();
  ++zmp_n_;
}

void DiagnosticsRecorder::attitude(double pitch, double roll, double planned_pitch) {
  pitch_sum_ += pitch;
  const double e = pitch - planned_pitch;
  pitch_sq_ += e * e;
  pitch_max_ = std::max(pitch_max_, std::abs(e));
  roll_sq_ += roll * roll;
  roll_max_ = std::max(roll_max_, std::abs(roll));
  ++attitude_n_;
}

void DiagnosticsRecorder::close_stance() {
  if (stance_samples_ >= 2) {
    slip_sum_ += (stance_last_ - stance_first_).norm();
    ++slip_steps_;
  }
  stance_samples_ = 0;
}

void DiagnosticsRecorder::stance(int step, const Eigen::Vector2d& sole_world) {
  // a new single support closes the previous one
  if (step != stance_step_) {
    close_stance();
    stance_step_ = step;
    stance_first_ = sole_world;
  }
  stance_last_ = sole_world;
  ++stance_samples_;
}

WalkDiagnostics DiagnosticsRecorder::finish(double speed_planned) const {
  DiagnosticsRecorder r = *this;
  r.close_stance();
  WalkDiagnostics d;
  d.cycles = r.cycles_;
  double all = 0.0;
  for (std::size_t i = 0; i < 12; ++i) {
    JointTracking& j = d.joints[i];
    j.name = names_[i];
    j.rms = rms(r.sum_sq_[i], r.cycles_);
    j.max = r.max_[i];
    j.mean = r.cycles_ > 0 ? r.sum_[i] / r.cycles_ : 0.0;
    j.saturated = share(r.saturated_[i], r.cycles_);
    j.clamped = share(r.clamped_[i], r.cycles_);
    j.peak_rate = r.peak_rate_[i];
    all += r.sum_sq_[i];
  }
  d.tracking_rms = rms(all, 12 * r.cycles_);
  d.unreachable = r.unreachable_;
  d.out_of_limits = r.out_of_limits_;
  d.zmp_rms_x = rms(r.zmp_sq_x_, r.zmp_n_);
  d.zmp_rms_y = rms(r.zmp_sq_y_, r.zmp_n_);
  d.zmp_mean_x = r.zmp_n_ > 0 ? r.zmp_sum_x_ / r.zmp_n_ : 0.0;
  d.zmp_samples = r.zmp_n_;
  d.flight = share(r.flight_, r.zmp_cycles_);
  d.pitch_mean = r.attitude_n_ > 0 ? r.pitch_sum_ / r.attitude_n_ : 0.0;
  d.pitch_rms = rms(r.pitch_sq_, r.attitude_n_);
  d.pitch_max = r.pitch_max_;
  d.roll_rms = rms(r.roll_sq_, r.attitude_n_);
  d.roll_max = r.roll_max_;
  d.slip_steps = r.slip_steps_;
  d.slip_per_step = r.slip_steps_ > 0 ? r.slip_sum_ / r.slip_steps_ : 0.0;
  d.speed_planned = speed_planned;
  return d;
}

nlohmann::json to_json(const WalkDiagnostics& d) {
  nlohmann::json joints = nlohmann::json::object();
  for (const auto& j : d.joints)
    joints[j.name] = {{"rms_deg", j.rms * to_deg}, {"max_deg", j.max * to_deg}, {"mean_deg", j.mean * to_deg},
                      {"saturated", j.saturated}, {"clamped", j.clamped}, {"peak_rate", j.peak_rate}};
  return {{"cycles", d.cycles},
          {"tracking_rms_deg", d.tracking_rms * to_deg},
          {"joints", joints},
          {"unreachable", d.unreachable},
          {"out_of_limits", d.out_of_limits},
          {"zmp_rms_x", d.zmp_rms_x},
          {"zmp_rms_y", d.zmp_rms_y},
          {"zmp_mean_x", d.zmp_mean_x},
          {"zmp_samples", d.zmp_samples},
          {"flight", d.flight},
          {"pitch_mean_deg", d.pitch_mean * to_deg},
          {"pitch_rms_deg", d.pitch_rms * to_deg},
          {"pitch_max_deg", d.pitch_max * to_deg},
          {"roll_rms_deg", d.roll_rms * to_deg},
          {"roll_max_deg", d.roll_max * to_deg},
          {"slip_per_step", d.slip_per_step},
          {"slip_steps", d.slip_steps},
          {"speed_planned", d.speed_planned}};
}

}  // namespace gs::agent::runtime
