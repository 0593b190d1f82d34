#include "agent/walk/footsteps.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gs::agent::walk {
namespace {

void check_field(const char* name, double v, double limit, const char* unit) {
  if (!(std::isfinite(v) && std::abs(v) <= limit + 1e-12)) {
    std::ostringstream s;
    s << "step request " << name << " = " << v << " " << unit << " is outside [" << -limit << ", " << limit << "]";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

void check_request(const StepRequest& request, const GaitParams& params) {
  check_field("forward", request.forward, params.step_length, "m/step (limit Ds)");
  check_field("lateral", request.lateral, params.lateral_step, "m/step (limit D_lat)");
  check_field("turn", request.turn, params.turn_angle, "rad/step (limit S_theta)");
}

int FootstepPlan::step_at(double t) const {
  if (steps.empty() || t < steps.front().lift || t >= steps.back().next) return -1;
  // last step that lifted at or before t
  auto it = std::upper_bound(steps.begin(), steps.end(), t, [](double v, const Footstep& s) { return v < s.lift; });
  return static_cast<int>(it - steps.begin()) - 1;
}

Pose2 FootstepPlan::final_foot(Side side) const {
  Pose2 p = side == Side::left ? left0 : right0;
  for (const auto& s : steps)
    if (s.swing == side) p = s.to;
  return p;
}

void replan_footsteps(FootstepPlan& plan, const GaitParams& params, const StepRequest& request, std::size_t keep,
                      int steps, const PlanTiming& timing) {
  check_request(request, params);
  if (steps < 0) throw std::invalid_argument("number of steps " + std::to_string(steps) + " must be >= 0");
  if (keep > plan.steps.size() || (keep > 0 && plan.steps[keep - 1].closing))
    throw std::invalid_argument("replan_footsteps: cannot keep " + std::to_string(keep) + " steps (the closing step ends the walk)");
  plan.steps.resize(keep);
  const double half = 0.5 * params.step_width;

  // where the kept steps leave the feet, which foot swings next and when
  Pose2 left = plan.final_foot(Side::left), right = plan.final_foot(Side::right);
  Side swing = Side::left;
  double lift = timing.start_hold + timing.start_shift;
  if (keep > 0) {
    swing = other(plan.steps.back().swing);
    lift = plan.steps.back().next;
  } else if (request.lateral < 0.0 || (request.lateral == 0.0 && request.turn < 0.0)) {
    // the leading foot swings first
    swing = Side::right;
  }

  // NOTE: zero steps from a stand only stands; otherwise a closing step follows the last one
  const int swings = (steps > 0 || keep > 0) ? steps + 1 : 0;
  for (int k = 0; k < swings; ++k) {
    const bool closing = (k == steps);
    Footstep st;
    st.swing = swing;
    st.closing = closing;
    st.support = swing == Side::left ? right : left;
    st.from = swing == Side::left ? left : right;
    const double s = side_sign(swing);

    // body frame beside the support foot, then the body motion of this step
    const Pose2 body = st.support.moved(0.0, s * half);
    Pose2 body_next = body;
    if (!closing) {
      // the start ramp: the first steps from a stand are shorter
      const std::size_t index = keep + static_cast<std::size_t>(k);
      const double share = index < static_cast<std::size_t>(std::max(timing.ramp_steps, 0))
                               ? static_cast<double>(index + 1) / (timing.ramp_steps + 1)
                               : 1.0;
      const double lat = (s * request.lateral > 0.0) ? 2.0 * request.lateral * share : 0.0;
      const double turn = (s * request.turn > 0.0) ? 2.0 * request.turn * share : 0.0;
      // translate along the mean heading of the step, then turn
      const Pose2 mid{body.x, body.y, body.theta + 0.5 * turn};
      const Pose2 moved = mid.moved(request.forward * share, lat);
      body_next = {moved.x, moved.y, wrap_angle(body.theta + turn)};
    }
    st.to = body_next.moved(0.0, s * half);

    // times of the step
    st.lift = lift;
    st.land = lift + params.step_period;
    st.next = closing ? st.land + timing.stop_shift : st.land + params.double_support;
    lift = st.next;

    (swing == Side::left ? left : right) = st.to;
    plan.steps.push_back(st);
    swing = other(swing);
  }
  plan.stop_end = plan.steps.empty() ? timing.start_hold : plan.steps.back().next;
  plan.end_time = plan.stop_end + timing.stop_hold;
}

FootstepPlan plan_footsteps(const GaitParams& params, const StepRequest& request, int steps, const PlanTiming& timing,
                            const Pose2& start) {
  FootstepPlan plan;
  const double half = 0.5 * params.step_width;
  plan.left0 = start.moved(0.0, half);
  plan.right0 = start.moved(0.0, -half);
  plan.start_hold_end = timing.start_hold;
  replan_footsteps(plan, params, request, 0, steps, timing);
  return plan;
}

}  // namespace gs::agent::walk
