#include "agent/runtime/joint_control.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gs::agent::runtime {

void JointControlOptions::validate() const {
  auto bad = [](const char* name, double v, const char* range) {
    throw std::invalid_argument(std::string("joint control ") + name + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(kp > 0.0 && kp <= 50.0)) bad("kp", kp, "in (0, 50] 1/s");
  if (!(feed_forward >= 0.0 && feed_forward <= 1.5)) bad("feed_forward", feed_forward, "in [0, 1.5]");
  if (!(predict >= 0.0 && predict <= 1.0)) bad("predict", predict, "in [0, 1]");
  if (!(limit_margin >= 0.0 && limit_margin < 0.2)) bad("limit_margin", limit_margin, "in [0, 0.2) rad");
  if (!(cycle > 0.0 && cycle <= 0.1)) bad("cycle", cycle, "in (0, 0.1] s");
}

JointController::JointController(const model::RobotType& type, const JointControlOptions& options)
    : type_(type), options_(options) {
  options_.validate();
}

double JointController::clamp_target(std::size_t i, double target) const {
  const auto& j = type_.joints[i];
  return std::clamp(target, j.min + options_.limit_margin, j.max - options_.limit_margin);
}

void JointController::set_predict(double predict) {
  JointControlOptions o = options_;
  o.predict = predict;
  o.validate();
  options_ = o;
}

std::vector<proto::HingeCommand> JointController::commands(const std::vector<double>& targets,
                                                           const std::vector<double>& measured) {
  const std::size_t n = type_.joints.size();
  if (targets.size() != n || measured.size() != n)
    throw std::invalid_argument("joint controller: expected " + std::to_string(n) + " targets and angles");
  std::vector<proto::HingeCommand> out;
  out.reserve(n);
  const bool have_previous = previous_.size() == n && sent_.size() == n;
  const double p = options_.predict, dt = options_.cycle;
  saturated_.assign(n, false);
  clamped_.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    // the target, its step since the last one, and where the joint is when this command acts
    const double target = clamp_target(i, targets[i]);
    clamped_[i] = target != targets[i];
    const double step = have_previous ? target - previous_[i] : 0.0;
    const double predicted = measured[i] + (have_previous ? p * dt * sent_[i] : 0.0);
    double v = options_.feed_forward * step / dt + options_.kp * ((target - p * step) - predicted);
    const double vmax = type_.joints[i].max_speed;
    saturated_[i] = std::abs(v) >= vmax;
    v = std::clamp(v, -vmax, vmax);
    out.push_back({type_.joints[i].effector, v});
  }
  previous_.resize(n);
  sent_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    previous_[i] = clamp_target(i, targets[i]);
    sent_[i] = out[i].velocity;
  }
  return out;
}

}  // namespace gs::agent::runtime
