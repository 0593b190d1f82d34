#include "agent/runtime/walk_measures.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gs::agent::runtime {

PlanRate::PlanRate(const model::RobotType& type, const std::array<std::size_t, 12>& legs) {
  for (std::size_t k = 0; k < 12; ++k) max_speed_[k] = type.joints[legs[k]].max_speed;
}

void PlanRate::observe(const WalkCycle& c) {
  if (have_ && c.t > t_ + 1e-9) {
    for (std::size_t k = 0; k < 12; ++k)
      worst_ = std::max(worst_, std::abs(c.plan.joints[k] - q_[k]) / (c.t - t_) / max_speed_[k]);
  }
  q_ = c.plan.joints;
  t_ = c.t;
  have_ = true;
}

ZmpMeasure::ZmpMeasure(const model::RobotType& type, const walk::LegGeometry& geometry) {
  model_to_torso_ << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  auto offset = [&](const char* body, walk::Side side) {
    const int b = type.body_index(body);
    if (b < 0) throw std::runtime_error(std::string("robot type has no body ") + body);
    return Eigen::Vector3d(model_to_torso_ * type.bodies[static_cast<std::size_t>(b)].pos - geometry.leg(side).sole);
  };
  left_offset_ = offset("lfoot", walk::Side::left);
  right_offset_ = offset("rfoot", walk::Side::right);
}

ZmpMeasure::Sample ZmpMeasure::observe(const WalkCycle& c, const Eigen::Vector2d& expected_world) {
  Sample out;
  auto in_torso = [&](const std::optional<FootForce>& f) -> std::optional<FootForce> {
    if (!f) return std::nullopt;
    return FootForce{model_to_torso_ * f->centre, model_to_torso_ * f->force};
  };
  const Eigen::Matrix3d lr = c.level * c.legs.left_sole.linear(), rr = c.level * c.legs.right_sole.linear();
  const Eigen::Vector3d lp = c.level * (c.legs.left_sole * left_offset_);
  const Eigen::Vector3d rp = c.level * (c.legs.right_sole * right_offset_);
  if (const auto z = measured_zmp(in_torso(c.state.left_foot), lr, lp, in_torso(c.state.right_foot), rr, rp))
    out.measured = z->head<2>();
  out.expected = plan_to_torso(c.plan, expected_world);
  if (out.measured) {
    measured_.push_back(*out.measured);
    expected_.push_back(out.expected);
  }
  return out;
}

ShakeMeasure::ShakeMeasure(const walk::LegGeometry& geometry, std::vector<double> double_support_starts)
    : geometry_(geometry), starts_(std::move(double_support_starts)) {}

void ShakeMeasure::observe(const WalkCycle& c) {
  if (next_ < starts_.size() && c.t >= starts_[next_]) {
    x_f_.push_back(measured_xf(geometry_, c.legs, c.level));
    while (next_ < starts_.size() && c.t >= starts_[next_]) ++next_;
  }
}

PlanCheck check_plan(walk::WalkEngine& engine, double duration) {
  PlanCheck check;
  int cycles = 0, outside = 0;
  for (double tp = kCycle; tp < duration - 1e-9; tp += kCycle, ++cycles) {
    const walk::WalkTargets tg = engine.targets_at(tp);
    if (!tg.reachable || !tg.within_limits) ++outside;
    check.zmp_miss = std::max(check.zmp_miss, (tg.zmp - tg.zmp_ref).norm());
  }
  check.outside = cycles > 0 ? static_cast<double>(outside) / cycles : 0.0;
  return check;
}

Eigen::Vector2d plan_to_torso(const walk::WalkTargets& tg, const Eigen::Vector2d& p) {
  return Eigen::Rotation2Dd(-tg.torso_yaw) * (p - tg.torso.head<2>());
}

}  // namespace gs::agent::runtime
