// World setup and teardown, robot bookkeeping, commands, trainer placement and read access.
#include "sim_server/physics/detail/step_pool.hpp"
#include "sim_server/physics/detail/world_impl.hpp"

#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <numbers>
#include <cmath>
#include <stdexcept>

namespace gs::sim::physics {
namespace {

// ODE's error and debug handlers abort when they return: ours throw, so that a failed check
// inside a step costs a reset, not the process; messages are only counted
void ode_error(int num, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  throw detail::OdeFault("ODE error " + std::to_string(num) + ": " + text);
}

void ode_message(int /*num*/, const char* /*msg*/, va_list /*ap*/) { ++detail::ode_message_count; }

void init_ode_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (dInitODE2(0) == 0) throw std::runtime_error("sim world: dInitODE2 failed");
    dAllocateODEDataForThread(dAllocateMaskAll);
    dSetErrorHandler(&ode_error);
    dSetDebugHandler(&ode_error);
    dSetMessageHandler(&ode_message);
  });
}

BodyState state_of(dBodyID b) {
  BodyState s;
  s.pos = detail::vec_of(dBodyGetPosition(b));
  s.rot = detail::rot_of(b);
  s.vel = detail::vec_of(dBodyGetLinearVel(b));
  s.ang_vel = detail::vec_of(dBodyGetAngularVel(b));
  return s;
}

}  // namespace

namespace detail {
Robot& WorldImpl::robot(RobotId id) {
  auto it = robots.find(id);
  if (it == robots.end()) throw std::out_of_range("sim world: no robot with id " + std::to_string(id));
  return it->second;
}
const Robot& WorldImpl::robot(RobotId id) const {
  auto it = robots.find(id);
  if (it == robots.end()) throw std::out_of_range("sim world: no robot with id " + std::to_string(id));
  return it->second;
}
}  // namespace detail

World::World(const SimModel& model, const WorldOptions& options) : impl_(std::make_unique<detail::WorldImpl>()) {
  if (options.threads < 1 || options.threads > 16)
    throw std::invalid_argument("sim world: threads = " + std::to_string(options.threads) + ", allowed 1..16");
  if (options.ode_threads < 1 || options.ode_threads > 16)
    throw std::invalid_argument("sim world: ode_threads = " + std::to_string(options.ode_threads) + ", allowed 1..16");
  if (options.ode_threads > 1 && !options.robot_collisions)
    throw std::invalid_argument("sim world: ode_threads > 1 needs robot collisions (one shared ODE world); "
                                "without them, threads steps the robots side by side");
  if (model.vision.interval_cycles < 1)
    throw std::invalid_argument("sim world: vision interval " + std::to_string(model.vision.interval_cycles) + " must be >= 1");
  if (model.world.action_delay_cycles < 0 || model.world.action_delay_cycles > 10)
    throw std::invalid_argument("sim world: action_delay_cycles = " + std::to_string(model.world.action_delay_cycles) + ", allowed 0..10");
  if (!(options.clock_origin >= 0.0 && options.clock_origin <= 1e6))
    throw std::invalid_argument("sim world: clock_origin = " + std::to_string(options.clock_origin) +
                                " s, allowed 0..1e6");
  init_ode_once();
  detail::WorldImpl& w = *impl_;
  w.model = &model;
  w.options = options;
  w.separate = !options.robot_collisions;
  w.rng.seed(options.seed);
  // rcssserver3d's clock is the float sum of the cycles it ran before: run them until it reads
  // the origin (a free-running sync-mode server spins idle until its first agent comes; it reads
  // 1366.57 after 68293 additions of 0.02f, at 1366.5708, where a float 1366.57 is 1366.5699 and
  // would step differently)
  if (options.clock == ClockMode::float32) {
    const float step = static_cast<float>(model.world.step);
    while (static_cast<double>(w.clock32) < options.clock_origin - 0.005) w.clock32 += step;
  }
  w.ground_tag = {detail::GeomTag::ground, 0, -1, &model.field.ground};
  w.obstacle_tag = {detail::GeomTag::obstacle, 0, -1, &model.field.obstacle};
  w.ball_tag = {detail::GeomTag::ball, 0, -1, &model.ball.surface};

  // partition 0: the field, and the ball at the centre spot
  detail::Partition& home = detail::add_partition(w);
  w.ball_body = dBodyCreate(home.world);
  dMass m;
  dMassSetSphereTotal(&m, model.ball.mass, model.ball.radius);
  dBodySetMass(w.ball_body, &m);
  dBodySetPosition(w.ball_body, 0.0, 0.0, model.ball.radius);
  w.ball_geom = dCreateSphere(home.space, model.ball.radius);
  dGeomSetBody(w.ball_geom, w.ball_body);
  dGeomSetData(w.ball_geom, &w.ball_tag);
  home.has_ball = true;
  w.ball_part = &home;
  detail::reset_init_positions(w);
  w.pool = std::make_unique<detail::StepPool>(options.threads);
}

World::~World() {
  detail::WorldImpl& w = *impl_;
  for (auto& [id, r] : w.robots) detail::destroy_robot(w, r);
  w.robots.clear();
  dGeomDestroy(w.ball_geom);
  dBodyDestroy(w.ball_body);
  for (auto& p : w.partitions) detail::destroy_partition(*p);
}

// ---- robots ----------------------------------------------------------------------------------

RobotId World::add_robot(int type, Team team, int unum) {
  detail::WorldImpl& w = *impl_;
  const model::RobotType& t = w.model->robots.type(type);
  const RobotId id = w.next_id++;
  detail::Robot& r = w.robots[id];
  r.id = id;
  r.type = type;
  r.team = team;
  r.unum = unum;
  r.model = &t;
  r.part = w.separate ? &detail::add_partition(w) : w.partitions.front().get();
  r.part->robots.push_back(id);
  detail::build_robot(w, r);
  r.home_x = w.model->robots.creation_pos.x();
  r.home_y = w.model->robots.creation_pos.y();
  r.home_heading = std::numbers::pi / 2.0;
  // a fixed calibration error per camera, drawn from the world's seeded generator
  std::uniform_real_distribution<double> u(-w.model->vision.calibration_error, w.model->vision.calibration_error);
  r.calibration_error = Eigen::Vector3d(u(w.rng), u(w.rng), u(w.rng));
  for (std::size_t j = 0; j < r.joints.size(); ++j) r.perception.joint_angles[j] = 0.0;
  r.perception.time = w.clock_reading();
  return id;
}

void World::set_robot_identity(RobotId id, Team team, int unum) {
  detail::Robot& r = impl_->robot(id);
  r.team = team;
  r.unum = unum;
}

void World::remove_robot(RobotId id) {
  detail::WorldImpl& w = *impl_;
  detail::Robot& r = w.robot(id);
  detail::Partition& p = *r.part;
  detail::destroy_robot(w, r);
  std::erase(p.robots, id);
  w.robots.erase(id);
  if (w.separate) {
    if (p.has_ball) detail::move_ball(w, *w.partitions.front());
    detail::remove_partition(w, p);
  }
}

bool World::has_robot(RobotId id) const { return impl_->robots.contains(id); }

std::vector<RobotId> World::robots() const {
  std::vector<RobotId> ids;
  for (const auto& [id, r] : impl_->robots) ids.push_back(id);
  return ids;
}

int World::robot_type(RobotId id) const { return impl_->robot(id).type; }
Team World::robot_team(RobotId id) const { return impl_->robot(id).team; }
int World::robot_unum(RobotId id) const { return impl_->robot(id).unum; }
const model::RobotType& World::robot_model(RobotId id) const { return *impl_->robot(id).model; }

// ---- commands --------------------------------------------------------------------------------

bool World::set_effector(RobotId id, std::string_view name, double velocity) {
  detail::Robot& r = impl_->robot(id);
  const int j = r.model->joint_index(name);
  if (j < 0) return false;
  r.incoming[static_cast<std::size_t>(j)] = velocity;
  return true;
}

void World::set_effector(RobotId id, int joint, double velocity) {
  detail::Robot& r = impl_->robot(id);
  if (joint < 0 || joint >= static_cast<int>(r.incoming.size()))
    throw std::out_of_range("sim world: joint index " + std::to_string(joint) + " out of range");
  r.incoming[static_cast<std::size_t>(joint)] = velocity;
}

void World::init(RobotId id) { impl_->robot(id).incoming_init = true; }

void World::beam(RobotId id, double x, double y, double angle) { impl_->robot(id).incoming_beam = detail::BeamCommand{x, y, angle}; }

void World::enable_beams(bool enabled) { impl_->beams_enabled = enabled; }

// ---- trainer placement -----------------------------------------------------------------------

void World::reset_robot(RobotId id, double x, double y, double heading) {
  detail::Robot& r = impl_->robot(id);
  detail::stand_robot(r, x, y, heading);
  r.home_x = x;
  r.home_y = y;
  r.home_heading = heading;
}

void World::move_robot(RobotId id, const Eigen::Vector3d& pos, double rot) {
  detail::place_robot(impl_->robot(id), pos, Eigen::AngleAxisd(rot, Eigen::Vector3d::UnitZ()).toRotationMatrix());
}

void World::set_robot_position(RobotId id, const Eigen::Vector3d& pos) {
  detail::Robot& r = impl_->robot(id);
  detail::place_robot(r, pos, detail::rot_of(r.bodies[0]));
}

void World::set_ball_position(const Eigen::Vector3d& pos) {
  dBodySetPosition(impl_->ball_body, pos.x(), pos.y(), pos.z());
  dBodySetLinearVel(impl_->ball_body, 0.0, 0.0, 0.0);
  dBodySetAngularVel(impl_->ball_body, 0.0, 0.0, 0.0);
  dBodyEnable(impl_->ball_body);
}

void World::set_ball_velocity(const Eigen::Vector3d& vel) {
  dBodySetLinearVel(impl_->ball_body, vel.x(), vel.y(), vel.z());
  dBodyEnable(impl_->ball_body);
}

// ---- reading ---------------------------------------------------------------------------------

const Perception& World::perception(RobotId id) const { return impl_->robot(id).perception; }
double World::time() const { return static_cast<double>(impl_->cycle) * impl_->model->world.step; }
double World::clock() const { return impl_->clock_reading(); }
const WorldStats& World::stats() const { return impl_->stats; }
const std::vector<RobotId>& World::last_fault_resets() const { return impl_->last_faults; }

BodyState World::body_state(RobotId id, int body) const {
  const detail::Robot& r = impl_->robot(id);
  if (body < 0 || body >= static_cast<int>(r.bodies.size()))
    throw std::out_of_range("sim world: body index " + std::to_string(body) + " out of range");
  return state_of(r.bodies[static_cast<std::size_t>(body)]);
}

double World::joint_angle(RobotId id, int joint) const {
  const detail::Robot& r = impl_->robot(id);
  return dJointGetHingeAngle(r.joints.at(static_cast<std::size_t>(joint)));
}

double World::joint_rate(RobotId id, int joint) const {
  const detail::Robot& r = impl_->robot(id);
  return dJointGetHingeAngleRate(r.joints.at(static_cast<std::size_t>(joint)));
}

Eigen::Vector3d World::camera_position(RobotId id) const {
  const detail::Robot& r = impl_->robot(id);
  return detail::vec_of(dBodyGetPosition(r.bodies[static_cast<std::size_t>(r.model->body_index("head"))]));
}

BodyState World::ball_state() const { return state_of(impl_->ball_body); }

double World::robot_mass(RobotId id) const {
  double total = 0.0;
  for (dBodyID b : impl_->robot(id).bodies) {
    dMass m;
    dBodyGetMass(b, &m);
    total += m.mass;
  }
  return total;
}

Eigen::Vector3d World::robot_com(RobotId id) const {
  double total = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (dBodyID b : impl_->robot(id).bodies) {
    dMass m;
    dBodyGetMass(b, &m);
    total += m.mass;
    moment += m.mass * detail::vec_of(dBodyGetPosition(b));
  }
  return moment / total;
}

bool World::robot_awake(RobotId id) const {
  for (dBodyID b : impl_->robot(id).bodies)
    if (dBodyIsEnabled(b)) return true;
  return false;
}

void World::inject_torso_velocity(RobotId id, const Eigen::Vector3d& vel) {
  dBodySetLinearVel(impl_->robot(id).bodies[0], vel.x(), vel.y(), vel.z());
}

}  // namespace gs::sim::physics
