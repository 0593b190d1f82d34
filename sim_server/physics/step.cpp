// One server cycle as a short list of stages, and the fault check that resets a robot whose
// state went NaN or exploded.
#include "sim_server/physics/detail/step_pool.hpp"
#include "sim_server/physics/detail/world_impl.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace gs::sim::physics {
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

int check_faults(WorldImpl& w, Partition& p) {
  int resets = 0;
  for (RobotId id : p.robots) {
    Robot& r = w.robot(id);
    bool ok = true;
    for (dBodyID b : r.bodies) ok = ok && sane(b);
    if (ok) continue;
    stand(r, r.home_x, r.home_y, r.home_heading);
    p.faults.push_back(id);
    ++resets;
  }
  if (p.has_ball && !sane(w.ball_body)) {
    const dReal* q = dBodyGetQuaternion(w.ball_body);
    if (!finite(q, 4)) dBodySetRotation(w.ball_body, std::array<dReal, 12>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}.data());
    dBodySetPosition(w.ball_body, 0.0, 0.0, w.model->ball.radius);
    dBodySetLinearVel(w.ball_body, 0.0, 0.0, 0.0);
    dBodySetAngularVel(w.ball_body, 0.0, 0.0, 0.0);
    ++resets;
  }
  p.resets += static_cast<std::uint64_t>(resets);
  return resets;
}

namespace {

using clock = std::chrono::steady_clock;

double seconds(clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// partitions worth a thread of their own: something in them is awake
bool awake(const WorldImpl& w, const Partition& p) {
  if (p.has_ball && dBodyIsEnabled(w.ball_body) != 0) return true;
  for (RobotId id : p.robots)
    for (dBodyID b : w.robot(id).bodies)
      if (dBodyIsEnabled(b) != 0) return true;
  return false;
}

// one partition's share of a cycle: sensors before, drag, contacts, one exact (big-matrix) step,
// sensors after; a state that is already bad never reaches ODE, and a failed ODE check inside
// the step resets the robots it broke. When everything in the partition is asleep, contacts and
// the step change nothing (ODE steps no disabled body, and only a command, a placement or the
// ball arriving wakes one, all before this): they are skipped, and the feet keep the contacts
// of the step in which they fell asleep, so that FRP reports the same as it would have
void step_partition(WorldImpl& w, Partition& p, bool is_awake) {
  const auto t0 = clock::now();
  p.faults.clear();
  sense_before_physics(w, p, is_awake);
  if (is_awake) {
    apply_drag(w, p);
    check_faults(w, p);
    const auto t1 = clock::now();
    try {
      collide(w, p);
      dWorldStep(p.world, w.model->world.step);
    } catch (const OdeFault&) {
      ++p.ode_errors;
      dJointGroupEmpty(p.contact_group);
      if (check_faults(w, p) == 0)
        for (RobotId id : p.robots) {
          Robot& r = w.robot(id);
          stand_robot(r, r.home_x, r.home_y, r.home_heading);
        }
    }
    p.ode_seconds += seconds(t1, clock::now());
  }
  sense_after_physics(w, p);
  if (is_awake) {
    dJointGroupEmpty(p.contact_group);
    check_faults(w, p);
  }
  p.work_seconds += seconds(t0, clock::now());
}

}  // namespace

}  // namespace detail

void World::step() {
  detail::WorldImpl& w = *impl_;
  const auto t0 = detail::clock::now();
  w.last_faults.clear();

  // on this thread: inits due now, the accelerometers, the ball to the robot it is about to
  // touch, effectors and beams due now (beam noise draws in robot order), the clock. NOTE: the
  // real server's order: a robot's ACC sees the velocity an init zeroed, not one a beam zeroed
  detail::realize_inits(w);
  detail::sense_acc(w);
  detail::place_ball(w);
  detail::realize_commands(w);
  ++w.cycle;
  // SimulationServer::Step: mSimTime += finalStep, both floats (one 0.02f step per cycle)
  if (w.options.clock == ClockMode::float32) w.clock32 += static_cast<float>(w.model->world.step);

  // the partitions, side by side when more than one has work; asleep ones cost little and run
  // on this thread
  const auto tp = detail::clock::now();
  w.busy.clear();
  for (auto& p : w.partitions) {
    if (detail::awake(w, *p)) w.busy.push_back(p.get());
    else detail::step_partition(w, *p, false);
  }
  w.pool->run(w.busy.size(), [&w](std::size_t i) { detail::step_partition(w, *w.busy[i], true); });
  const auto t1 = detail::clock::now();

  // on this thread: vision (noise draws in robot order), faults in robot order, counters
  detail::sense_vision(w);
  for (auto& p : w.partitions) {
    w.last_faults.insert(w.last_faults.end(), p->faults.begin(), p->faults.end());
    w.stats.fault_resets += std::exchange(p->resets, 0);
    w.stats.ode_errors += std::exchange(p->ode_errors, 0);
    w.stats.ode_seconds += std::exchange(p->ode_seconds, 0.0);
    w.stats.work_seconds += std::exchange(p->work_seconds, 0.0);
  }
  std::sort(w.last_faults.begin(), w.last_faults.end());
  ++w.stats.cycles;
  w.stats.ode_messages = detail::ode_message_count.load();
  const auto t2 = detail::clock::now();
  w.stats.work_seconds += detail::seconds(t0, tp) + detail::seconds(t1, t2);  // the serial parts
  w.stats.cycle_seconds += detail::seconds(t0, t2);
}

}  // namespace gs::sim::physics
