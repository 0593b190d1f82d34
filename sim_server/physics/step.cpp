// One server cycle as a short list of stages, and the fault check that resets a robot whose
// state went NaN or exploded.
#include "sim_server/physics/detail/world_impl.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <numbers>

namespace gs::sim {
namespace detail {
namespace {

bool finite(const dReal* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// a body is sane when finite, on the scale of a soccer field and not flying apart
bool sane(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* v = dBodyGetLinearVel(b);
  const dReal* a = dBodyGetAngularVel(b);
  if (!finite(p, 3) || !finite(v, 3) || !finite(a, 3) || !finite(dBodyGetRotation(b), 12)) return false;
  const double lim_pos = 1000.0;   // m
  const double lim_vel = 100.0;    // m/s
  const double lim_ang = 1000.0;   // rad/s
  return std::abs(p[0]) < lim_pos && std::abs(p[1]) < lim_pos && std::abs(p[2]) < lim_pos &&
         Eigen::Vector3d(v[0], v[1], v[2]).norm() < lim_vel && Eigen::Vector3d(a[0], a[1], a[2]).norm() < lim_ang;
}

void stand(Robot& r, double x, double y, double heading) {
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(heading - std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  reset_pose(r, Eigen::Vector3d(x, y, r.model->torso_height_standing), rot);
  for (auto& slot : r.incoming) slot.reset();
  for (auto& line : r.queued)
    for (auto& slot : line) slot.reset();
  r.incoming_beam.reset();
  for (auto& slot : r.queued_beam) slot.reset();
}

}  // namespace

void stand_robot(Robot& r, double x, double y, double heading) { stand(r, x, y, heading); }

int check_faults(WorldImpl& w) {
  int resets = 0;
  for (auto& [id, r] : w.robots) {
    bool ok = true;
    for (dBodyID b : r.bodies) ok = ok && sane(b);
    if (ok) continue;
    stand(r, r.home_x, r.home_y, r.home_heading);
    w.last_faults.push_back(id);
    ++resets;
  }
  if (!sane(w.ball_body)) {
    const dReal* q = dBodyGetQuaternion(w.ball_body);
    if (!finite(q, 4)) dBodySetRotation(w.ball_body, std::array<dReal, 12>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}.data());
    dBodySetPosition(w.ball_body, 0.0, 0.0, w.model->ball.radius);
    dBodySetLinearVel(w.ball_body, 0.0, 0.0, 0.0);
    dBodySetAngularVel(w.ball_body, 0.0, 0.0, 0.0);
    ++resets;
  }
  w.stats.fault_resets += static_cast<std::uint64_t>(resets);
  return resets;
}

}  // namespace detail

void World::step() {
  using clock = std::chrono::steady_clock;
  detail::WorldImpl& w = *impl_;
  const auto t0 = clock::now();
  w.last_faults.clear();

  // pre-physics: effectors and beams due now, accelerometer sample, drag
  detail::realize_commands(w);
  detail::sense_before_physics(w);
  detail::apply_drag(w);

  // physics: contacts and one exact (big-matrix) step; a state that is already bad never
  // reaches ODE, and a failed ODE check inside the step resets the robots it broke
  detail::check_faults(w);
  const auto t1 = clock::now();
  try {
    detail::collide(w);
    dWorldStep(w.world, w.model->world.step);
  } catch (const detail::OdeFault&) {
    ++w.stats.ode_errors;
    dJointGroupEmpty(w.contact_group);
    if (detail::check_faults(w) == 0)
      for (auto& [id, r] : w.robots) detail::stand_robot(r, r.home_x, r.home_y, r.home_heading);
  }
  const auto t2 = clock::now();

  // post-physics: clock, perceptors, contact joints gone, fault check
  ++w.cycle;
  if (w.game.play_mode != PlayMode::before_kick_off && w.game.play_mode != PlayMode::game_over)
    w.game.game_time += w.model->world.step;
  detail::sense_after_physics(w);
  dJointGroupEmpty(w.contact_group);
  detail::check_faults(w);

  ++w.stats.cycles;
  w.stats.ode_messages = detail::ode_message_count.load();
  w.stats.ode_seconds += std::chrono::duration<double>(t2 - t1).count();
  w.stats.cycle_seconds += std::chrono::duration<double>(clock::now() - t0).count();
}

}  // namespace gs::sim
