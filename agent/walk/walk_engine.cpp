#include "agent/walk/walk_engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agent/walk/swing.hpp"

namespace gs::agent::walk {
namespace {

double mean_angle(double a, double b) { return std::atan2(std::sin(a) + std::sin(b), std::cos(a) + std::cos(b)); }

// the torso's orientation in the world: heading, then the forward lean
Eigen::Matrix3d torso_rotation(double yaw, double pitch) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// a sole pose in the world as the IK's target in the torso frame
Eigen::Isometry3d foot_in_torso(const FootPose& f, const Eigen::Vector3d& torso, const Eigen::Matrix3d& rt) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = rt.transpose() * (Eigen::Vector3d(f.x, f.y, f.z) - torso);
  t.linear() = rt.transpose() * Eigen::AngleAxisd(f.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

// the feet, support and phase at time t
void fill_feet(const FootstepPlan& plan, const GaitParams& params, double t, WalkTargets& out) {
  auto flat = [](const Pose2& p) { return FootPose{p.x, p.y, 0.0, p.theta}; };
  const int k = plan.step_at(t);
  if (k < 0) {
    const bool before = plan.steps.empty() || t < plan.steps.front().lift;
    out.left = flat(before ? plan.left0 : plan.final_foot(Side::left));
    out.right = flat(before ? plan.right0 : plan.final_foot(Side::right));
    out.step = -1;
    if (before && !plan.steps.empty() && t >= plan.start_hold_end) {
      out.phase = SupportPhase::double_support;
      out.phase_start = plan.start_hold_end;
    } else {
      out.phase = SupportPhase::stand;
      out.phase_start = before ? 0.0 : plan.stop_end;
    }
    return;
  }
  const Footstep& st = plan.steps[static_cast<std::size_t>(k)];
  out.step = k;
  out.support = other(st.swing);
  FootPose swing;
  if (t < st.land) {
    swing = swing_foot(st.from, st.to, params.swing_height, params.step_period, t - st.lift, params.swing_ramp).pose;
    out.phase = SupportPhase::single_support;
    out.phase_start = st.lift;
  } else {
    swing = flat(st.to);
    out.phase = SupportPhase::double_support;
    out.phase_start = st.land;
  }
  (st.swing == Side::left ? out.left : out.right) = swing;
  (st.swing == Side::left ? out.right : out.left) = flat(st.support);
}

// the arms: a fixed shoulder pitch plus a swing with the opposite foot (half the feet's
// distance along the heading: zero with the feet side by side)
void fill_arms(const GaitParams& params, WalkTargets& out) {
  const Eigen::Vector2d heading(std::cos(out.torso_yaw), std::sin(out.torso_yaw));
  const double right_ahead = 0.5 * (Eigen::Vector2d(out.right.x - out.left.x, out.right.y - out.left.y)).dot(heading);
  out.arms = {params.arm_pitch + params.arm_swing * right_ahead, params.arm_pitch - params.arm_swing * right_ahead};
}

// the whole-body CoM minus the pelvis point, in the heading frame, for the targets' legs and arms
Eigen::Vector3d com_from_pelvis(const LegGeometry& geometry, const WalkTargets& t) {
  const LegAngles ql{t.joints[0], t.joints[1], t.joints[2], t.joints[3], t.joints[4], t.joints[5]};
  const LegAngles qr{t.joints[6], t.joints[7], t.joints[8], t.joints[9], t.joints[10], t.joints[11]};
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(t.torso_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return lean * (geometry.com(ql, qr, t.arms) - geometry.pelvis());
}

// pelvis, torso and the two legs' IK from the CoM (x, y), c_z and the feet. With com_tracking
// w > 0 and the standing pose's whole-body CoM offset from the pelvis (heading frame), the
// pelvis also moves by -w times how far the whole-body CoM has moved from that offset (the
// legs' own mass: a swinging leg carries the CoM with it), found by a few fixed-point steps.
void fill_body(const LegGeometry& geometry, const GaitParams& params, double cz, WalkTargets& out,
               const Eigen::Vector3d* standing_offset = nullptr) {
  out.torso_yaw = mean_angle(out.left.yaw, out.right.yaw);
  out.torso_pitch = params.torso_pitch;
  const double c = std::cos(out.torso_yaw), s = std::sin(out.torso_yaw);
  const Eigen::Vector3d base{out.com.x() - params.com_offset * c, out.com.y() - params.com_offset * s,
                             cz + geometry.ankle_height()};
  const Eigen::Matrix3d rt = torso_rotation(out.torso_yaw, out.torso_pitch);
  out.pelvis = base;
  out.torso = out.pelvis - rt * geometry.pelvis();
  fill_arms(params, out);
  solve_legs(geometry, out);
  if (standing_offset == nullptr || params.com_tracking <= 0.0) return;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const Eigen::Vector3d d = com_from_pelvis(geometry, out) - *standing_offset;
    out.pelvis.x() = base.x() - params.com_tracking * (c * d.x() - s * d.y());
    out.pelvis.y() = base.y() - params.com_tracking * (s * d.x() + c * d.y());
    out.torso = out.pelvis - rt * geometry.pelvis();
    solve_legs(geometry, out);
  }
}

void check_options(const WalkOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("walk option " + what); };
  if (!(o.plan_dt >= 0.001 && o.plan_dt <= 0.02)) bad("plan_dt = " + std::to_string(o.plan_dt) + " s is outside [0.001, 0.02]");
  if (o.preview_steps < 4 || o.preview_steps > 50) bad("preview_steps = " + std::to_string(o.preview_steps) + " is outside [4, 50]");
  if (!(o.min_support_accel > 0.0 && o.min_support_accel <= gravity))
    bad("min_support_accel = " + std::to_string(o.min_support_accel) + " m/s^2 is outside (0, 9.81]");
  if (!(o.change_delay >= 0.0 && o.change_delay <= 10.0))
    bad("change_delay = " + std::to_string(o.change_delay) + " steps is outside [0, 10]");
  const PlanTiming& t = o.timing;
  if (!(t.start_hold >= 0.0 && t.start_shift >= 0.05 && t.stop_shift >= 0.05 && t.stop_hold >= 0.0 &&
        t.start_hold + t.start_shift + t.stop_shift + t.stop_hold < 60.0))
    bad("timing: start_hold and stop_hold must be >= 0 s and start_shift, stop_shift >= 0.05 s");
  if (t.ramp_steps < 0 || t.ramp_steps > 50) bad("timing: ramp_steps = " + std::to_string(t.ramp_steps) + " is outside [0, 50]");
}

}  // namespace

void solve_legs(const LegGeometry& geometry, WalkTargets& targets) {
  const Eigen::Matrix3d rt = torso_rotation(targets.torso_yaw, targets.torso_pitch);
  targets.reachable = targets.within_limits = true;
  for (Side side : {Side::left, Side::right}) {
    const FootPose& f = side == Side::left ? targets.left : targets.right;
    const IkResult r = leg_ik(geometry, side, foot_in_torso(f, targets.torso, rt));
    const std::size_t base = side == Side::left ? 0 : 6;
    for (std::size_t i = 0; i < 6; ++i) targets.joints[base + i] = r.q[i];
    targets.reachable = targets.reachable && r.reachable;
    targets.within_limits = targets.within_limits && r.within_limits;
  }
}

WalkEngine::WalkEngine(const GaitParams& params, const LegGeometry& geometry, const StepRequest& request, int steps,
                       const WalkOptions& options)
    : params_(params), geometry_(geometry), options_(options) {
  params_.validate();
  check_options(options_);
  plan_ = plan_footsteps(params_, request, steps, options_.timing);
  feasibility_ = check_vertical(params_);

  // the pendulum's height offset from the standing pose's whole-body CoM
  WalkTargets stand;
  fill_feet(plan_, params_, 0.0, stand);
  const Eigen::Vector2d c0 = zmp_reference(plan_, params_, 0.0);
  stand.com = {c0.x(), c0.y(), 0.0};
  fill_body(geometry_, params_, params_.a0, stand);
  const LegAngles ql{stand.joints[0], stand.joints[1], stand.joints[2], stand.joints[3], stand.joints[4], stand.joints[5]};
  const LegAngles qr{stand.joints[6], stand.joints[7], stand.joints[8], stand.joints[9], stand.joints[10], stand.joints[11]};
  const Eigen::Vector3d com_torso = geometry_.com(ql, qr, stand.arms);
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(stand.torso_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pendulum_offset_ = stand.torso.z() + (lean * com_torso).z() - params_.a0;
  model_com_offset_ = lean * (com_torso - geometry_.pelvis());

  cx_.assign(1, c0.x());
  cy_.assign(1, c0.y());
  committed_ = 1;  // sample 0: the standing CoM
  rebuild_grid();
}

void WalkEngine::rebuild_grid() {
  // the grid, keeping the committed samples
  const double dt = options_.plan_dt;
  const std::size_t n = std::max(static_cast<std::size_t>(std::ceil(plan_.end_time / dt)) + 2, committed_ + 1);
  cx_.resize(n, cx_[committed_ - 1]);
  cy_.resize(n, cy_[committed_ - 1]);

  // the replanning points: the middle of each single support, and where planning stopped
  // NOTE: a window's pinned start leaves a small velocity kink; mid-swing is where h is least
  // affected by a clamped (infeasible) vertical acceleration, which sits near the step ends
  std::vector<std::size_t> points{committed_ - 1};
  for (const auto& st : plan_.steps)
    points.push_back(static_cast<std::size_t>(std::ceil((st.lift + 0.5 * params_.step_period) / dt - 1e-9)));
  std::sort(points.begin(), points.end());
  boundaries_.assign(1, 0);
  for (std::size_t b : points)
    if (b > boundaries_.back() && b < n - 1) boundaries_.push_back(b);
  boundaries_.push_back(n - 1);
  next_boundary_ = static_cast<std::size_t>(
      std::find(boundaries_.begin(), boundaries_.end(), committed_ - 1) - boundaries_.begin());
}

bool WalkEngine::set_request(const StepRequest& request, int steps) {
  check_request(request, params_);
  if (steps < 0) throw std::invalid_argument("number of steps " + std::to_string(steps) + " must be >= 0");

  // keep the steps that lifted off within the committed CoM
  const double tc = static_cast<double>(committed_ - 1) * options_.plan_dt;
  std::size_t keep = 0;
  const double horizon = tc + options_.change_delay * (params_.step_period + params_.double_support);
  while (keep < plan_.steps.size() && plan_.steps[keep].lift <= horizon + 1e-12) ++keep;
  if (keep > 0 && plan_.steps[keep - 1].closing) return false;
  if (keep == 0 && committed_ > 1) return false;  // a plan that only stands, already planned to its end
  replan_footsteps(plan_, params_, request, keep, steps, options_.timing);
  rebuild_grid();
  return true;
}

double WalkEngine::h_at(double t) {
  const Height z = com_height(plan_, params_, t);
  double support = gravity + z.accel;
  if (support < options_.min_support_accel) {
    support = options_.min_support_accel;
    ++clamped_;
  }
  return std::max(z.z + pendulum_offset_, 0.01) / support;
}

void WalkEngine::solve_window() {
  const double dt = options_.plan_dt;
  const std::size_t last = cx_.size() - 1;
  const std::size_t b = boundaries_[next_boundary_], next = boundaries_[next_boundary_ + 1];
  const auto preview =
      static_cast<std::size_t>(std::ceil(options_.preview_steps * (params_.step_period + params_.double_support) / dt));
  const std::size_t e = std::min(last, next + preview);
  const std::size_t n = e - b;

  // references on the window's samples b+1..e
  hbuf_.resize(n);
  pxbuf_.resize(n);
  pybuf_.resize(n);
  sxbuf_.resize(n);
  sybuf_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(b + 1 + i) * dt;
    hbuf_[i] = h_at(t);
    const Eigen::Vector2d p = zmp_reference(plan_, params_, t);
    pxbuf_[i] = p.x();
    pybuf_[i] = p.y();
  }

  // pinned start, zero velocity at the far end
  if (n < 2 || !solve_pendulum(hbuf_, pxbuf_, pybuf_, dt, Start::pinned, cx_[b], cy_[b], sxbuf_, sybuf_, scratch_)) {
    // NOTE: unreachable with h > 0; keep the plan finite anyway
    sxbuf_ = pxbuf_;
    sybuf_ = pybuf_;
  }

  // keep the samples up to the next replanning point
  for (std::size_t i = b + 1; i <= next && i - b - 1 < n; ++i) {
    cx_[i] = sxbuf_[i - b - 1];
    cy_[i] = sybuf_[i - b - 1];
  }
  committed_ = next + 1;
  ++next_boundary_;
}

void WalkEngine::plan_until(std::size_t index) {
  index = std::min(index, cx_.size() - 1);
  while (committed_ <= index && next_boundary_ + 1 < boundaries_.size()) solve_window();
}

void WalkEngine::plan_all() { plan_until(cx_.size() - 1); }

Eigen::Vector2d WalkEngine::zmp_sample(std::size_t i) {
  // Eqs. 3/4 with the discrete acceleration of Eq. 6 (at rest before the plan and after its end)
  const std::size_t last = cx_.size() - 1;
  const std::size_t im = i == 0 ? 0 : i - 1, ip = std::min(i + 1, last);
  const double dt = options_.plan_dt;
  const double h = h_at(static_cast<double>(i) * dt);
  const double ax = (cx_[im] - 2.0 * cx_[i] + cx_[ip]) / (dt * dt);
  const double ay = (cy_[im] - 2.0 * cy_[i] + cy_[ip]) / (dt * dt);
  return {cx_[i] - h * ax, cy_[i] - h * ay};
}

WalkTargets WalkEngine::targets_at(double t) {
  WalkTargets out;
  out.t = std::max(t, 0.0);
  const double dt = options_.plan_dt;
  const std::size_t last = cx_.size() - 1;
  const double u = std::min(out.t / dt, static_cast<double>(last));
  const auto i = std::min(static_cast<std::size_t>(u), last - 1);
  const double frac = u - static_cast<double>(i);
  plan_until(i + 2);

  // CoM and ZMPs
  const Height z = com_height(plan_, params_, out.t);
  out.com = {cx_[i] + frac * (cx_[i + 1] - cx_[i]), cy_[i] + frac * (cy_[i + 1] - cy_[i]), z.z + pendulum_offset_};
  out.zmp_ref = zmp_reference(plan_, params_, out.t);
  const int clamped_before = clamped_;
  out.zmp = (1.0 - frac) * zmp_sample(i) + frac * zmp_sample(i + 1);
  clamped_ = clamped_before;  // recomputing h for the ZMP does not count as clamping again

  // feet, pelvis and joints
  fill_feet(plan_, params_, out.t, out);
  fill_body(geometry_, params_, z.z, out, &model_com_offset_);
  return out;
}

Eigen::Vector2d WalkEngine::expected_zmp(double t) const { return zmp_reference(plan_, params_, std::max(t, 0.0)); }

std::vector<double> WalkEngine::double_support_starts() const {
  std::vector<double> v;
  for (const auto& st : plan_.steps) v.push_back(st.land);
  return v;
}

WalkTargets standing_pose(const GaitParams& params, const LegGeometry& geometry, const WalkOptions& options) {
  WalkEngine engine(params, geometry, StepRequest{}, 0, options);
  return engine.targets_at(0.0);
}

}  // namespace gs::agent::walk
