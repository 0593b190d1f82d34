#include "agent/runtime/fitness.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gs::agent::runtime {
namespace {

void require_nonnegative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0)
    throw std::invalid_argument(std::string("fitness option ") + name + " = " + std::to_string(value) +
                                " must be a finite number >= 0");
}

}  // namespace

void FitnessOptions::validate() const {
  require_nonnegative(gamma1, "gamma1");
  require_nonnegative(gamma2, "gamma2");
  require_nonnegative(gamma3, "gamma3");
  require_nonnegative(shake_threshold, "shake_threshold");
  require_nonnegative(shake_penalty, "shake_penalty");
  require_nonnegative(fall_penalty, "fall_penalty");
  require_nonnegative(infeasible_penalty, "infeasible_penalty");
  require_nonnegative(overspeed_penalty, "overspeed_penalty");
  require_nonnegative(overspeed_limit, "overspeed_limit");
  require_nonnegative(limit_penalty, "limit_penalty");
  require_nonnegative(zmp_miss_penalty, "zmp_miss_penalty");
  require_nonnegative(zmp_miss_allowed, "zmp_miss_allowed");
  if (direction && std::abs(direction->norm() - 1.0) > 1e-9)
    throw std::invalid_argument("fitness option direction must be a unit vector");
}

FitnessTerms score(const TrialRecord& record, const FitnessOptions& options) {
  if (record.zmp_expected.size() != record.zmp_measured.size())
    throw std::invalid_argument("trial record: " + std::to_string(record.zmp_expected.size()) +
                                " expected ZMP samples but " + std::to_string(record.zmp_measured.size()) +
                                " measured ones");
  FitnessTerms t;

  // Eq. 19: distance walked (or progress along the commanded direction)
  const Eigen::Vector2d moved = record.end - record.start;
  t.f_dis = options.direction ? moved.dot(*options.direction) : moved.norm();

  // Eq. 20: summed distance between measured and expected ZMP
  for (std::size_t k = 0; k < record.zmp_expected.size(); ++k)
    t.f_zmp += (record.zmp_measured[k] - record.zmp_expected[k]).norm();

  // Eq. 21-22: a penalty for each double-support start whose CoM is off the feet centre
  for (double xf : record.shake_xf)
    if (!(std::abs(xf) < options.shake_threshold)) t.f_shake += options.shake_penalty;

  // Eq. 23, and the penalties for a plan the robot cannot follow
  t.f_falling = record.fell ? options.fall_penalty : 0.0;
  t.f_infeasible = record.feasible ? 0.0 : options.infeasible_penalty;
  t.f_overspeed = options.overspeed_penalty * std::max(0.0, record.plan_speed - options.overspeed_limit);
  t.f_model = options.limit_penalty * record.plan_outside +
              options.zmp_miss_penalty * std::max(0.0, record.plan_zmp_miss - options.zmp_miss_allowed);
  t.F = options.gamma1 * t.f_dis - options.gamma2 * t.f_zmp - options.gamma3 * t.f_shake - t.f_falling - t.f_infeasible -
        t.f_overspeed - t.f_model;
  return t;
}

double target_score(const TargetWalk& walk, double max_time, double fall_penalty) {
  if (!(max_time > 0.0)) throw std::invalid_argument("target_score: max_time must be > 0, not " + std::to_string(max_time));
  if (walk.reached && !(walk.time > 0.0))
    throw std::invalid_argument("target_score: a reached target needs a time > 0, not " + std::to_string(walk.time));
  const double made_good = walk.reached ? walk.start_distance / walk.time
                                        : (walk.start_distance - walk.end_distance) / max_time;
  return made_good - (walk.fell ? fall_penalty : 0.0);
}

}  // namespace gs::agent::runtime
