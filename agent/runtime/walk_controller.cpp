#include "agent/runtime/walk_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "agent/runtime/goto_steer.hpp"

namespace gs::agent::runtime {
namespace {

// the plan's body pose now: the torso's position and heading
walk::Pose2 plan_pose(const walk::WalkTargets& tg) { return {tg.torso.x(), tg.torso.y(), tg.torso_yaw}; }

}  // namespace

WalkController::WalkController(const walk::GaitParams& gait, const walk::LegGeometry& geometry,
                               const walk::WalkOptions& timing, int steps_ahead, double speedup)
    : gait_(gait), geometry_(geometry), timing_(timing), steps_ahead_(steps_ahead), speedup_(speedup) {
  if (steps_ahead < 1 || steps_ahead > 50)
    throw std::invalid_argument("walk controller: steps_ahead = " + std::to_string(steps_ahead) + " must be in 1..50");
  if (!(speedup >= 0.0 && speedup <= 1.0))
    throw std::invalid_argument("walk controller: speedup = " + std::to_string(speedup) + " must be in [0, 1]");
}

void WalkController::begin(const walk::StepRequest& request, int steps) {
  engine_.emplace(gait_, geometry_, request, steps, timing_);
  request_ = request;
  now_ = walk::WalkTargets{};
  tw_ = 0.0;
  last_step_ = -2;
  due_ = false;
  closing_ = steps == 0;
  yaw_offsets_.clear();
  ++walks_;
}

const walk::WalkTargets& WalkController::observe(double tw, std::optional<double> heading) {
  now_ = engine_->targets_at(tw);
  tw_ = tw;
  if (heading) {
    const double stride = 2.0 * (gait_.step_period + gait_.double_support);
    yaw_offsets_.emplace_back(tw, walk::wrap_angle(*heading - now_.torso_yaw));
    while (yaw_offsets_.front().first < tw - stride + 1e-9) yaw_offsets_.pop_front();
  }
  due_ = now_.step != last_step_ && now_.step >= 0 && !closing_;
  if (due_) last_step_ = now_.step;
  return now_;
}

walk::Pose2 WalkController::steady(const Eigen::Vector2d& xy) const {
  double sin_sum = 0.0, cos_sum = 0.0;
  for (const auto& [when, offset] : yaw_offsets_) {
    sin_sum += std::sin(offset);
    cos_sum += std::cos(offset);
  }
  const double offset = yaw_offsets_.empty() ? 0.0 : std::atan2(sin_sum, cos_sum);
  return {xy.x(), xy.y(), walk::wrap_angle(now_.torso_yaw + offset)};
}

walk::Pose2 WalkController::ahead(const walk::Pose2& from) const {
  // the plan's body pose once the steps the engine keeps on a change are walked: set_request
  // keeps those lifting off before the committed CoM's end plus change_delay steps; at a lift-off
  // the CoM is committed to the middle of that step's single support
  const double horizon = tw_ + 0.5 * gait_.step_period + timing_.change_delay * (gait_.step_period + gait_.double_support);
  const auto& steps = engine_->footsteps().steps;
  std::optional<std::size_t> last;
  for (std::size_t k = 0; k < steps.size() && steps[k].lift <= horizon; ++k) last = k;
  const walk::Pose2 later = !last || steps[*last].land <= tw_ ? plan_pose(now_) : body_after_step(engine_->footsteps(), *last);
  return predict_pose(from, plan_pose(now_), later);
}

bool WalkController::decide(const StepDecision& decision) {
  switch (decision.kind) {
    case StepDecision::Kind::keep:
      return false;
    case StepDecision::Kind::close:
      (void)engine_->set_request(walk::StepRequest{}, 0);  // false: the walk closes already
      closing_ = true;
      return false;
    case StepDecision::Kind::request: {
      walk::StepRequest r = decision.request;
      if (decision.limit_speedup && speedup_ > 0.0)
        r.forward = std::min(r.forward, request_.forward + speedup_ * gait_.step_length);
      if (!engine_->set_request(r, steps_ahead_)) return false;
      request_ = r;
      return true;
    }
  }
  return false;
}

int WalkController::steps_lifted(double tw) const {
  int n = 0;
  for (const auto& st : engine_->footsteps().steps)
    if (st.lift <= tw) ++n;
  return n;
}

}  // namespace gs::agent::runtime
