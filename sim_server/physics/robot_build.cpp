// Robot construction and placement: ODE bodies, masses, colliders and hinges from the model
// data, and the rigid moves of beam, trainer move and reset.
#include "sim_server/physics/detail/world_impl.hpp"

#include <stdexcept>

namespace gs::sim::physics::detail {
namespace {

void set_ode_rot(dBodyID b, const Eigen::Matrix3d& r) {
  dMatrix3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[4 * i + j] = r(i, j);
  m[3] = m[7] = m[11] = 0.0;
  dBodySetRotation(b, m);
}

// SoccerBase::MoveAndRotateAgent zeroes the velocities and nothing else: a sleeping body stays
// asleep, and an awake one keeps ODE's idle count. NOTE: a robot beamed every cycle therefore
// falls asleep after ODE's 10 idle steps and skips one step, as on the real server (its
// perception then repeats the angles with GYR 0): dBodyEnable would restart that count
void zero_velocities(dBodyID b) {
  dBodySetLinearVel(b, 0.0, 0.0, 0.0);
  dBodySetAngularVel(b, 0.0, 0.0, 0.0);
}

dMass mass_of(const model::Body& b) {
  dMass m;
  switch (b.shape) {
    case model::Shape::box: dMassSetBoxTotal(&m, b.mass, b.size.x(), b.size.y(), b.size.z()); break;
    case model::Shape::sphere: dMassSetSphereTotal(&m, b.mass, b.radius); break;
    case model::Shape::capsule: dMassSetCapsuleTotal(&m, b.mass, 3, b.radius, b.length); break;
  }
  return m;
}

dGeomID geom_of(dSpaceID space, const model::Body& b) {
  switch (b.shape) {
    case model::Shape::box: return dCreateBox(space, b.size.x(), b.size.y(), b.size.z());
    case model::Shape::sphere: return dCreateSphere(space, b.radius);
    case model::Shape::capsule: return dCreateCapsule(space, b.radius, b.length);
  }
  return nullptr;
}

}  // namespace

Eigen::Matrix3d rot_of(dBodyID b) {
  const dReal* m = dBodyGetRotation(b);
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[4 * i + j];
  return r;
}

Eigen::Vector3d vec_of(const dReal* v) { return {v[0], v[1], v[2]}; }

void build_robot(WorldImpl& w, Robot& r) {
  const model::RobotType& t = *r.model;
  const model::JointDefaults& jd = w.model->robots.joint;
  const Eigen::Vector3d origin = w.model->robots.creation_pos;
  r.space = dSimpleSpaceCreate(r.part->space);
  dSpaceSetCleanup(r.space, 0);
  r.tags.resize(t.bodies.size());
  dGeomSetData(reinterpret_cast<dGeomID>(r.space), r.tags.data());  // marks a robot's space

  // bodies: mass distribution of the shape, centre at the model position, no rotation
  for (std::size_t i = 0; i < t.bodies.size(); ++i) {
    const model::Body& b = t.bodies[i];
    dBodyID body = dBodyCreate(r.part->world);
    const dMass m = mass_of(b);
    dBodySetMass(body, &m);
    const Eigen::Vector3d p = origin + b.pos;
    dBodySetPosition(body, p.x(), p.y(), p.z());
    r.bodies.push_back(body);

    // collider: tagged with the robot, the body and its surface parameters
    dGeomID g = nullptr;
    if (b.collider) {
      g = geom_of(r.space, b);
      dGeomSetBody(g, body);
      r.tags[i].kind = GeomTag::robot_part;
      r.tags[i].robot = r.id;
      r.tags[i].body = static_cast<int>(i);
      r.tags[i].surface = &w.model->robot_side(b.contact.empty() ? std::string("nao_default") : b.contact);
      dGeomSetData(g, &r.tags[i]);
    }
    r.geoms.push_back(g);
    if (!b.frp.empty()) r.feet.push_back(FootSensor{b.frp, static_cast<int>(i), {}, {}, {}});
  }

  // hinges: body 1 is the child so that the ODE angle is the child's rotation about the axis
  for (const model::Joint& j : t.joints) {
    dJointID h = dJointCreateHinge(r.part->world, nullptr);
    dJointAttach(h, r.bodies[static_cast<std::size_t>(j.child_body)], r.bodies[static_cast<std::size_t>(j.parent_body)]);
    const Eigen::Vector3d a = origin + j.anchor;
    dJointSetHingeAnchor(h, a.x(), a.y(), a.z());
    dJointSetHingeAxis(h, j.axis.x(), j.axis.y(), j.axis.z());
    dJointSetHingeParam(h, dParamLoStop, j.min);
    dJointSetHingeParam(h, dParamHiStop, j.max);
    dJointSetHingeParam(h, dParamCFM, jd.cfm);
    dJointSetHingeParam(h, dParamStopCFM, jd.stop_cfm);
    dJointSetHingeParam(h, dParamStopERP, jd.stop_erp);
    dJointSetHingeParam(h, dParamFudgeFactor, jd.fudge_factor);
    dJointSetHingeParam(h, dParamBounce, jd.stop_bounce);
    dJointSetHingeParam(h, dParamFMax, jd.max_force);
    dJointSetHingeParam(h, dParamVel, 0.0);
    r.joints.push_back(h);
  }

  // command pipeline: one slot per joint, `delay` cycles deep
  const auto delay = static_cast<std::size_t>(w.model->world.action_delay_cycles);
  r.incoming.assign(t.joints.size(), std::nullopt);
  r.queued.assign(t.joints.size(), std::deque<std::optional<double>>(delay, std::nullopt));
  r.queued_beam.assign(delay, std::nullopt);
  r.queued_init.assign(delay, false);
  r.perception.joint_angles.assign(t.joints.size(), 0.0);
}

void destroy_robot(WorldImpl& /*w*/, Robot& r) {
  for (dJointID j : r.joints) dJointDestroy(j);
  for (dGeomID g : r.geoms)
    if (g != nullptr) dGeomDestroy(g);
  dSpaceDestroy(r.space);
  for (dBodyID b : r.bodies) dBodyDestroy(b);
  r.joints.clear();
  r.geoms.clear();
  r.bodies.clear();
}

void place_robot(Robot& r, const Eigen::Vector3d& torso_pos, const Eigen::Matrix3d& torso_rot) {
  // SoccerBase::MoveAndRotateAgent: the rotation that takes the torso to `torso_rot`,
  // applied to every body about the torso centre
  r.placed = true;
  const Eigen::Vector3d p0 = vec_of(dBodyGetPosition(r.bodies[0]));
  const Eigen::Matrix3d turn = torso_rot * rot_of(r.bodies[0]).transpose();
  for (dBodyID b : r.bodies) {
    const Eigen::Vector3d p = torso_pos + turn * (vec_of(dBodyGetPosition(b)) - p0);
    const Eigen::Matrix3d rot = turn * rot_of(b);
    dBodySetPosition(b, p.x(), p.y(), p.z());
    set_ode_rot(b, rot);
    zero_velocities(b);
  }
}

void reset_pose(Robot& r, const Eigen::Vector3d& torso_pos, const Eigen::Matrix3d& torso_rot) {
  // the creation configuration (all joints at zero) around the given torso pose
  r.placed = true;
  for (std::size_t i = 0; i < r.bodies.size(); ++i) {
    const Eigen::Vector3d p = torso_pos + torso_rot * r.model->bodies[i].pos;
    dBodySetPosition(r.bodies[i], p.x(), p.y(), p.z());
    set_ode_rot(r.bodies[i], torso_rot);
    zero_velocities(r.bodies[i]);
    dBodySetForce(r.bodies[i], 0.0, 0.0, 0.0);
    dBodySetTorque(r.bodies[i], 0.0, 0.0, 0.0);
    dBodyEnable(r.bodies[i]);  // our reset wakes the robot and restarts its idle count
  }
  for (dJointID j : r.joints) dJointSetHingeParam(j, dParamVel, 0.0);
  r.acc_last_vel.setZero();
  r.acc.setZero();
}

}  // namespace gs::sim::physics::detail
