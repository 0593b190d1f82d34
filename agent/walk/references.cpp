#include "agent/walk/references.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "agent/walk/com_solver.hpp"

namespace gs::agent::walk {
namespace {

// cubic Hermite from (p0, v0) to (p1, v1) over duration T, at t in [0, T]: value, rate, accel
template <typename V>
void hermite(const V& p0, const V& v0, const V& p1, const V& v1, double T, double t, V* p, V* v, V* a) {
  const double s = std::clamp(t / T, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  if (p) *p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * T * v0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * T * v1;
  if (v) *v = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * T * v0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * T * v1) / T;
  if (a) *a = ((12 * s - 6) * p0 + (6 * s - 4) * T * v0 + (-12 * s + 6) * p1 + (6 * s - 2) * T * v1) / (T * T);
}

Eigen::Vector2d dir(const Pose2& p) { return {std::cos(p.theta), std::sin(p.theta)}; }

Eigen::Vector2d on_foot(const Pose2& foot, double forward) {
  return Eigen::Vector2d(foot.x, foot.y) + forward * dir(foot);
}

// the middle of two feet plus the ZMP offset along their mean heading
Eigen::Vector2d middle(const Pose2& a, const Pose2& b, double offset) {
  const double heading = std::atan2(std::sin(a.theta) + std::sin(b.theta), std::cos(a.theta) + std::cos(b.theta));
  return Eigen::Vector2d(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)) + offset * Eigen::Vector2d(std::cos(heading), std::sin(heading));
}

}  // namespace

Eigen::Vector2d zmp_reference(const FootstepPlan& plan, const GaitParams& params, double t) {
  const double off = params.zmp_offset;
  const double rate = (params.zmp_toe - params.zmp_heel) / params.step_period;  // b1 of Eq. 2
  const Eigen::Vector2d start_mid = middle(plan.left0, plan.right0, off);
  if (plan.steps.empty() || t < plan.start_hold_end) return start_mid;

  // start shift: middle -> heel end of the first support foot
  const Footstep& first = plan.steps.front();
  if (t < first.lift) {
    Eigen::Vector2d p;
    hermite<Eigen::Vector2d>(start_mid, Eigen::Vector2d::Zero(), on_foot(first.support, params.zmp_heel + off),
                             rate * dir(first.support), first.lift - plan.start_hold_end, t - plan.start_hold_end, &p,
                             nullptr, nullptr);
    return p;
  }
  const int k = plan.step_at(t);
  if (k < 0) return middle(plan.final_foot(Side::left), plan.final_foot(Side::right), off);
  const Footstep& st = plan.steps[static_cast<std::size_t>(k)];

  // single support: Eq. 2 under the support foot
  if (t < st.land) return on_foot(st.support, params.zmp_heel + off + rate * (t - st.lift));

  // double support: end of this ramp -> start of the next one (or the final middle)
  const Eigen::Vector2d p0 = on_foot(st.support, params.zmp_toe + off);
  const Eigen::Vector2d v0 = rate * dir(st.support);
  Eigen::Vector2d p1, v1;
  if (static_cast<std::size_t>(k) + 1 < plan.steps.size()) {
    const Pose2& next_support = plan.steps[static_cast<std::size_t>(k) + 1].support;
    p1 = on_foot(next_support, params.zmp_heel + off);
    v1 = rate * dir(next_support);
  } else {
    p1 = middle(plan.final_foot(Side::left), plan.final_foot(Side::right), off);
    v1 = Eigen::Vector2d::Zero();
  }
  Eigen::Vector2d p;
  hermite<Eigen::Vector2d>(p0, v0, p1, v1, st.next - st.land, t - st.land, &p, nullptr, nullptr);
  return p;
}

Height com_height(const FootstepPlan& plan, const GaitParams& params, double t) {
  Height h{params.a0, 0.0, 0.0};
  if (plan.steps.empty() || t < plan.start_hold_end) return h;
  const double Ts = params.step_period;

  // start shift: (a0, 0) -> start of Eq. 1
  const Footstep& first = plan.steps.front();
  if (t < first.lift) {
    hermite<double>(params.a0, 0.0, params.height(0.0), params.height_rate(0.0), first.lift - plan.start_hold_end,
                    t - plan.start_hold_end, &h.z, &h.rate, &h.accel);
    return h;
  }
  const int k = plan.step_at(t);
  if (k < 0) return h;
  const Footstep& st = plan.steps[static_cast<std::size_t>(k)];

  // single support: Eq. 1
  if (t < st.land) {
    const double tau = t - st.lift;
    return {params.height(tau), params.height_rate(tau), params.height_accel(tau)};
  }

  // double support: bridge to the next step's Eq. 1, or down to the stand
  const bool last = static_cast<std::size_t>(k) + 1 == plan.steps.size();
  hermite<double>(params.height(Ts), params.height_rate(Ts), last ? params.a0 : params.height(0.0),
                  last ? 0.0 : params.height_rate(0.0), st.next - st.land, t - st.land, &h.z, &h.rate, &h.accel);
  return h;
}

VerticalFeasibility check_vertical(const GaitParams& params) {
  VerticalFeasibility f;
  const double Ts = params.step_period, Td = params.double_support;
  f.min_support_accel = gravity + params.height_accel(0.0);
  f.min_height = f.max_height = params.a0;
  double worst_t = 0.0;
  bool worst_in_ds = false;

  // sample the single support and the double support bridge finely
  constexpr int samples = 2000;
  auto visit = [&](double z, double accel, double t, double dt_weight, bool ds) {
    const double support = gravity + accel;
    if (support < f.min_support_accel) {
      f.min_support_accel = support;
      worst_t = t;
      worst_in_ds = ds;
    }
    if (support <= 0.0) f.infeasible_time += dt_weight;
    f.min_height = std::min(f.min_height, z);
    f.max_height = std::max(f.max_height, z);
  };
  for (int i = 0; i < samples; ++i) {
    const double tau = (i + 0.5) * Ts / samples;
    visit(params.height(tau), params.height_accel(tau), tau, Ts / samples, false);
  }
  for (int i = 0; i < samples; ++i) {
    const double tau = (i + 0.5) * Td / samples;
    double z = 0, a = 0;
    hermite<double>(params.height(Ts), params.height_rate(Ts), params.height(0.0), params.height_rate(0.0), Td, tau, &z,
                    nullptr, &a);
    visit(z, a, Ts + tau, Td / samples, true);
  }
  // the ends of single support exactly (the extremes of a quadratic acceleration may sit there)
  visit(params.height(0.0), params.height_accel(0.0), 0.0, 0.0, false);
  visit(params.height(Ts), params.height_accel(Ts), Ts, 0.0, false);

  // verdict
  std::ostringstream why;
  if (f.min_support_accel <= 0.0) {
    why << "g + cdd_z = " << f.min_support_accel << " m/s^2 <= 0 at t = " << worst_t << " s of the step ("
        << (worst_in_ds ? "double support bridge" : "single support, Eq. 1") << "); the feet unload for "
        << f.infeasible_time << " s per step";
  }
  if (f.min_height <= 0.0) why << (why.tellp() > 0 ? "; " : "") << "c_z falls to " << f.min_height << " m <= 0";
  f.reason = why.str();
  f.feasible = f.reason.empty();
  return f;
}

}  // namespace gs::agent::walk
