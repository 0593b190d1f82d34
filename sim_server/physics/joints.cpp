// Pre-physics realization of the agent's commands (HingeEffector, BeamEffector) and the drag
// controller, as rcssserver3d does them.
#include "sim_server/physics/detail/world_impl.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace gs::sim::physics::detail {
namespace {

// takes the command that is due now out of a delay line and feeds the newest one in
template <typename T>
std::optional<T> shift(std::deque<std::optional<T>>& line, std::optional<T>& incoming) {
  if (line.empty()) return std::exchange(incoming, std::nullopt);
  std::optional<T> due = line.front();
  line.pop_front();
  line.push_back(std::exchange(incoming, std::nullopt));
  return due;
}

void realize_hinge(const model::Joint& j, dJointID h, double command) {
  // HingeEffector::Realize: clamp to the max speed; write only strictly inside the limits
  const double v = std::clamp(command, -j.max_speed, j.max_speed);
  const double angle = dJointGetHingeAngle(h);
  if (angle > j.min && angle < j.max) dJointSetHingeParam(h, dParamVel, v);
  // a non-zero command wakes the (first) body, and with it the robot's island
  if (command != 0.0) {
    dBodyID b = dJointGetBody(h, 0);
    if (b != nullptr && !dBodyIsEnabled(b)) dBodyEnable(b);
  }
}

void realize_beam(WorldImpl& w, Robot& r, BeamCommand b) {
  if (!w.beams_enabled || !std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.angle)) return;
  // optional beam noise (uniform, as the real server's 0.05 m and 10 degrees)
  if (w.options.beam_noise) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    b.x += 0.05 * u(w.rng);
    b.y += 0.05 * u(w.rng);
    b.angle += 10.0 * std::numbers::pi / 180.0 * u(w.rng);
  }
  // an agent beams within its own half
  const FieldModel& f = w.model->field;
  if (!w.options.beam_anywhere) {
    b.x = std::clamp(b.x, -f.length / 2.0, 0.0);
    b.y = std::clamp(b.y, -f.width / 2.0, f.width / 2.0);
  }
  // team coordinates to world: the right team's view is turned by 180 degrees
  const bool right = r.team == Team::right;
  const Eigen::Vector3d pos(right ? -b.x : b.x, right ? -b.y : b.y, w.model->world.beam_height);
  const double heading = b.angle + (right ? std::numbers::pi : 0.0);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(heading - std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  place_robot(r, pos, rot);
  r.home_x = pos.x();
  r.home_y = pos.y();
  r.home_heading = heading;
}

void realize_init(WorldImpl& w, Robot& r) {
  // InitEffector: the team's next init position (GameStateAspect::RequestInitPosition), turned
  // to face the opponent's goal, with SoccerBase::MoveAndRotateAgent
  const std::size_t side = r.team == Team::right ? 1 : 0;
  Eigen::Vector3d& next = w.init_pos[side];
  const Eigen::Vector3d pos = next;
  const double radius = w.model->world.beam_height;  // the real server's AgentRadius
  next.y() -= 3.0 * radius;
  if (next.y() < -w.model->field.width / 2.0) {
    next.y() = w.model->field.width / 2.0 - 2.0 * radius;
    next.x() += 2.0 * radius;  // NOTE: for both teams, as the real server does
  }
  const double rot = side == 0 ? -std::numbers::pi / 2.0 : std::numbers::pi / 2.0;
  place_robot(r, pos, Eigen::AngleAxisd(rot, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  r.home_x = pos.x();
  r.home_y = pos.y();
  r.home_heading = rot + std::numbers::pi / 2.0;
  r.perception.initialized = true;
}

}  // namespace

void reset_init_positions(WorldImpl& w) {
  const FieldModel& f = w.model->field;
  const double radius = w.model->world.beam_height;
  w.init_pos[0] = Eigen::Vector3d(-f.length / 2.0 + 2.0 * radius, f.width / 2.0 - 2.0 * radius, radius);
  w.init_pos[1] = Eigen::Vector3d(f.length / 2.0 - 2.0 * radius, f.width / 2.0 - 2.0 * radius, radius);
}

void realize_inits(WorldImpl& w) {
  for (auto& [id, r] : w.robots) {
    r.perception.initialized = false;
    bool due = r.incoming_init;
    if (!r.queued_init.empty()) {
      due = r.queued_init.front();
      r.queued_init.pop_front();
      r.queued_init.push_back(r.incoming_init);
    }
    r.incoming_init = false;
    if (due) realize_init(w, r);
  }
}

void realize_commands(WorldImpl& w) {
  for (auto& [id, r] : w.robots) {
    // hinge effectors due in this step
    for (std::size_t j = 0; j < r.joints.size(); ++j) {
      const std::optional<double> due = shift(r.queued[j], r.incoming[j]);
      if (due) realize_hinge(r.model->joints[j], r.joints[j], *due);
    }
    // the beam due in this step
    const std::optional<BeamCommand> beam = shift(r.queued_beam, r.incoming_beam);
    if (beam) realize_beam(w, r, *beam);
  }
}

void apply_drag(WorldImpl& w, Partition& p) {
  // DragController: F = -c v and T = -c w on every awake body, not scaled by mass
  auto drag = [](dBodyID b, double lin, double ang) {
    if (!dBodyIsEnabled(b)) return;
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* a = dBodyGetAngularVel(b);
    dBodyAddForce(b, -lin * v[0], -lin * v[1], -lin * v[2]);
    dBodyAddTorque(b, -ang * a[0], -ang * a[1], -ang * a[2]);
  };
  const model::Drag& d = w.model->robots.drag;
  for (RobotId id : p.robots)
    for (dBodyID b : w.robot(id).bodies) drag(b, d.linear, d.angular);
  if (p.has_ball) drag(w.ball_body, w.model->ball.linear_drag, w.model->ball.angular_drag);
}

}  // namespace gs::sim::physics::detail
