// Partitions of a World: creating the ODE worlds with the real server's settings and a copy of
// the static field, and moving the ball between them.
#include "sim_server/physics/detail/step_pool.hpp"  // complete for ~WorldImpl
#include "sim_server/physics/detail/world_impl.hpp"

#include <algorithm>
#include <limits>

namespace gs::sim::physics::detail {

WorldImpl::WorldImpl() = default;
WorldImpl::~WorldImpl() = default;

// ---- partitions --------------------------------------------------------------------------------

Partition& add_partition(WorldImpl& w) {
  auto part = std::make_unique<Partition>();
  Partition& p = *part;
  const WorldParams& wp = w.model->world;
  p.world = dWorldCreate();
  dWorldSetGravity(p.world, wp.gravity.x(), wp.gravity.y(), wp.gravity.z());
  dWorldSetERP(p.world, wp.erp);
  dWorldSetCFM(p.world, wp.cfm);
  dWorldSetContactSurfaceLayer(p.world, wp.contact_surface_layer);
  dWorldSetAutoDisableFlag(p.world, wp.auto_disable ? 1 : 0);
  p.space = dSimpleSpaceCreate(nullptr);
  dSpaceSetCleanup(p.space, 0);
  p.contact_group = dJointGroupCreate(0);

  // island stepping: a private self-threaded implementation (ODE's default one is shared by
  // all worlds, which forbids stepping two worlds on two threads), or ODE's pool of threads
  auto fail = [&](const char* what) {
    destroy_partition(p);
    throw std::runtime_error(std::string("sim world: ") + what);
  };
  if (w.options.ode_threads == 1) {
    p.threading = dThreadingAllocateSelfThreadedImplementation();
    if (p.threading == nullptr) fail("ODE threading is not available");
  } else {
    p.threading = dThreadingAllocateMultiThreadedImplementation();
    if (p.threading == nullptr) fail("ODE threading is not available");
    p.ode_pool = dThreadingAllocateThreadPool(static_cast<unsigned>(w.options.ode_threads), 0, dAllocateFlagBasicData, nullptr);
    if (p.ode_pool == nullptr) fail("ODE's thread pool could not be created");
    dThreadingThreadPoolServeMultiThreadedImplementation(p.ode_pool, p.threading);
    dWorldSetStepIslandsProcessingMaxThreadCount(p.world, static_cast<unsigned>(w.options.ode_threads));
  }
  dWorldSetStepThreadingImplementation(p.world, dThreadingImplementationGetFunctions(p.threading), p.threading);

  // the static field: ground plane and goal obstacles
  p.ground_geom = dCreatePlane(p.space, 0.0, 0.0, 1.0, 0.0);
  dGeomSetData(p.ground_geom, &w.ground_tag);
  for (const StaticBox& b : w.model->field.goal_boxes) {
    dGeomID g = dCreateBox(p.space, b.size.x(), b.size.y(), b.size.z());
    dGeomSetPosition(g, b.centre.x(), b.centre.y(), b.centre.z());
    dGeomSetData(g, &w.obstacle_tag);
    p.obstacle_geoms.push_back(g);
  }
  w.partitions.push_back(std::move(part));
  return p;
}

void destroy_partition(Partition& p) {
  if (p.world != nullptr) dWorldSetStepThreadingImplementation(p.world, nullptr, nullptr);
  if (p.ode_pool != nullptr) {
    dThreadingImplementationShutdownProcessing(p.threading);
    dThreadingFreeThreadPool(p.ode_pool);
    p.ode_pool = nullptr;
  }
  if (p.threading != nullptr) dThreadingFreeImplementation(p.threading);
  p.threading = nullptr;
  if (p.contact_group != nullptr) dJointGroupDestroy(p.contact_group);
  p.contact_group = nullptr;
  for (dGeomID g : p.obstacle_geoms) dGeomDestroy(g);
  p.obstacle_geoms.clear();
  if (p.ground_geom != nullptr) dGeomDestroy(p.ground_geom);
  p.ground_geom = nullptr;
  if (p.space != nullptr) dSpaceDestroy(p.space);
  p.space = nullptr;
  if (p.world != nullptr) dWorldDestroy(p.world);
  p.world = nullptr;
}

void remove_partition(WorldImpl& w, Partition& p) {
  destroy_partition(p);
  std::erase_if(w.partitions, [&](const std::unique_ptr<Partition>& q) { return q.get() == &p; });
}

// ---- the ball ----------------------------------------------------------------------------------

void move_ball(WorldImpl& w, Partition& to) {
  if (w.ball_part == &to) return;
  dBodyID from = w.ball_body;
  dBodyID b = dBodyCreate(to.world);
  dMass m;
  dBodyGetMass(from, &m);
  dBodySetMass(b, &m);
  const dReal* pos = dBodyGetPosition(from);
  dBodySetPosition(b, pos[0], pos[1], pos[2]);
  dBodySetQuaternion(b, dBodyGetQuaternion(from));
  const dReal* v = dBodyGetLinearVel(from);
  dBodySetLinearVel(b, v[0], v[1], v[2]);
  const dReal* a = dBodyGetAngularVel(from);
  dBodySetAngularVel(b, a[0], a[1], a[2]);
  const dReal* f = dBodyGetForce(from);
  dBodySetForce(b, f[0], f[1], f[2]);
  const dReal* t = dBodyGetTorque(from);
  dBodySetTorque(b, t[0], t[1], t[2]);
  // asleep stays asleep; ODE's sleep countdown itself cannot be copied and starts again
  if (dBodyIsEnabled(from) == 0) dBodyDisable(b);

  dSpaceRemove(w.ball_part->space, w.ball_geom);
  dSpaceAdd(to.space, w.ball_geom);
  dGeomSetBody(w.ball_geom, b);
  dBodyDestroy(from);
  w.ball_body = b;
  w.ball_part->has_ball = false;
  to.has_ball = true;
  w.ball_part = &to;
  ++w.stats.ball_moves;
}

namespace {

// distance from a point to the union of a robot's collider boxes (0 inside); robots whose torso
// is over a metre away (no NAO part is that far from its torso) are not looked at closer
double distance_to(const Robot& r, const Eigen::Vector3d& q, double reach) {
  const double torso = (vec_of(dBodyGetPosition(r.bodies[0])) - q).norm();
  if (torso > 1.0 + reach) return torso;
  double best = std::numeric_limits<double>::infinity();
  for (dGeomID g : r.geoms) {
    if (g == nullptr) continue;
    dReal box[6];
    dGeomGetAABB(g, box);
    Eigen::Vector3d d;
    for (int k = 0; k < 3; ++k) d[k] = std::max({box[2 * k] - q[k], 0.0, q[k] - box[2 * k + 1]});
    best = std::min(best, d.norm());
  }
  return best;
}

}  // namespace

void place_ball(WorldImpl& w) {
  if (!w.separate) return;
  // near: within reach of this step's motion (ball speed, and a fast limb's few m/s)
  const Eigen::Vector3d ball = vec_of(dBodyGetPosition(w.ball_body));
  const double speed = vec_of(dBodyGetLinearVel(w.ball_body)).norm();
  const double reach = w.model->ball.radius + 0.05 + (speed + 5.0) * w.model->world.step;
  Partition* nearest = nullptr;
  double nearest_d = std::numeric_limits<double>::infinity();
  int near = 0;
  double here_d = std::numeric_limits<double>::infinity();  // to the robot the ball is with
  for (const auto& [id, r] : w.robots) {
    const double d = distance_to(r, ball, 2.0 * reach);
    if (r.part == w.ball_part) here_d = d;
    if (d < reach) {
      ++near;
      if (d < nearest_d) {
        nearest_d = d;
        nearest = r.part;
      }
    }
  }
  if (near > 1) ++w.stats.ball_conflicts;
  if (here_d < reach) return;                                 // stays with its robot
  if (nearest != nullptr) {
    move_ball(w, *nearest);
  } else if (w.ball_part != w.partitions.front().get() && here_d > 2.0 * reach) {
    move_ball(w, *w.partitions.front());                      // clear of every robot: home
  }
}

}  // namespace gs::sim::physics::detail
