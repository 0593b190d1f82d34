#include "agent/runtime/goto_steer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gs::agent::runtime {

void SteerOptions::validate() const {
  auto bad = [](const char* name, double v, const char* range) {
    throw std::invalid_argument(std::string("steer option ") + name + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(arrive_radius > 0.0 && arrive_radius <= 5.0)) bad("arrive_radius", arrive_radius, "in (0, 5] m");
  if (!(turn_gain > 0.0 && turn_gain <= 1.0)) bad("turn_gain", turn_gain, "in (0, 1]");
  if (!(min_forward >= 0.0 && min_forward <= 1.0)) bad("min_forward", min_forward, "in [0, 1]");
  if (!(lateral_range >= 0.0 && lateral_range <= 10.0)) bad("lateral_range", lateral_range, "in [0, 10] m");
  if (!(slow_time >= 0.0 && slow_time <= 10.0)) bad("slow_time", slow_time, "in [0, 10] s");
  if (!(slow_min > 0.0 && slow_min <= 1.0)) bad("slow_min", slow_min, "in (0, 1]");
}

SteerCommand steer(const walk::Pose2& pose, const Eigen::Vector2d& target, const walk::GaitParams& gait,
                   const SteerOptions& options) {
  options.validate();
  if (!(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta)))
    throw std::invalid_argument("steer: the robot's pose is not finite");
  if (!target.allFinite()) throw std::invalid_argument("steer: the target is not finite");

  // where the target lies from the robot
  SteerCommand c;
  const Eigen::Vector2d to = target - Eigen::Vector2d(pose.x, pose.y);
  c.distance = to.norm();
  c.bearing_error = c.distance > 0.0 ? walk::wrap_angle(std::atan2(to.y(), to.x()) - pose.theta) : 0.0;
  if (c.distance <= options.arrive_radius) {
    c.arrived = true;
    return c;
  }

  // the forward step: Ds, less within the slow-down's range of the target
  const double e = c.bearing_error;
  const double slow_range = options.slow_time * gait.step_length / (gait.step_period + gait.double_support);
  const double step = slow_range > 0.0 && c.distance < slow_range
                          ? gait.step_length * std::max(options.slow_min, c.distance / slow_range)
                          : gait.step_length;

  // close: step onto it without turning (or close the walk when it lies behind)
  if (c.distance < options.lateral_range) {
    const double ahead = c.distance * std::cos(e), aside = c.distance * std::sin(e);
    if (ahead < 0.0) {
      c.passed = true;
      return c;
    }
    c.request.forward = std::min(ahead, step);
    c.request.lateral = std::clamp(aside, -gait.lateral_step, gait.lateral_step);
    return c;
  }

  // far: turn toward it and keep walking, slower the more it lies aside
  c.request.turn = std::clamp(options.turn_gain * e, -gait.turn_angle, gait.turn_angle);
  c.request.forward = step * std::max(options.min_forward, std::cos(e));
  return c;
}

walk::Pose2 predict_pose(const walk::Pose2& measured, const walk::Pose2& plan_now, const walk::Pose2& plan_later) {
  // the plan's motion, in the plan's body frame now, then applied to the measured pose
  const double c = std::cos(plan_now.theta), s = std::sin(plan_now.theta);
  const double dx = plan_later.x - plan_now.x, dy = plan_later.y - plan_now.y;
  return measured.moved(c * dx + s * dy, -s * dx + c * dy, walk::wrap_angle(plan_later.theta - plan_now.theta));
}

walk::Pose2 body_after_step(const walk::FootstepPlan& plan, std::size_t index) {
  if (index >= plan.steps.size())
    throw std::out_of_range("body_after_step: step " + std::to_string(index) + " of a plan of " +
                            std::to_string(plan.steps.size()));
  const walk::Footstep& st = plan.steps[index];
  const double mean = st.support.theta + 0.5 * walk::wrap_angle(st.to.theta - st.support.theta);
  return {0.5 * (st.support.x + st.to.x), 0.5 * (st.support.y + st.to.y), walk::wrap_angle(mean)};
}

}  // namespace gs::agent::runtime
