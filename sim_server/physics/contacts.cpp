// Collision detection and contact joints, as SimSpark's Space and ContactJointHandler do it:
// a robot's own parts never collide, at most WorldParams::max_contacts points per geom pair,
// surfaces mixed per pair, mu infinite (friction through force-dependent slip), and joint
// feedback on every contact that touches a foot with a force resistance perceptor.
#include "sim_server/physics/detail/world_impl.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace gs::sim::physics::detail {
namespace {

const GeomTag* tag_of(dGeomID g) { return static_cast<const GeomTag*>(dGeomGetData(g)); }

bool is_robot_space(dGeomID g) {
  return dGeomIsSpace(g) != 0 && dGeomGetData(g) != nullptr;
}

FootSensor* foot_of(WorldImpl& w, const GeomTag* t) {
  if (t->kind != GeomTag::robot_part) return nullptr;
  Robot& r = w.robots.at(t->robot);
  for (FootSensor& f : r.feet)
    if (f.body == t->body) return &f;
  return nullptr;
}

struct Pass {
  WorldImpl& w;
  Partition& p;
};

void collide_geoms(Pass& pass, dGeomID g1, dGeomID g2) {
  WorldImpl& w = pass.w;
  const GeomTag* t1 = tag_of(g1);
  const GeomTag* t2 = tag_of(g2);
  if (t1 == nullptr || t2 == nullptr) return;
  dBodyID b1 = dGeomGetBody(g1);
  dBodyID b2 = dGeomGetBody(g2);
  if (b1 == nullptr && b2 == nullptr) return;
  if (t1->kind == GeomTag::robot_part && t2->kind == GeomTag::robot_part && t1->robot == t2->robot) return;
  // the robot side (if any) comes first, so that feedback f1 is the force on the robot
  if (t1->kind != GeomTag::robot_part && t2->kind == GeomTag::robot_part) {
    std::swap(g1, g2);
    std::swap(t1, t2);
    std::swap(b1, b2);
  }

  // contact points
  std::array<dContact, 8> contacts{};
  const int max_n = std::min<int>(w.model->world.max_contacts, static_cast<int>(contacts.size()));
  const int n = dCollide(g1, g2, max_n, &contacts[0].geom, sizeof(dContact));
  if (n <= 0) return;

  // mixed surface of the pair
  const SurfaceMix s = mix_surfaces(*t1->surface, *t2->surface);
  dSurfaceParameters sp{};
  sp.mu = dInfinity;
  if (s.soft_erp_mode) { sp.mode |= dContactSoftERP; sp.soft_erp = s.soft_erp; }
  if (s.soft_cfm_mode) { sp.mode |= dContactSoftCFM; sp.soft_cfm = s.soft_cfm; }
  if (s.slip_mode) { sp.mode |= dContactSlip1 | dContactSlip2; sp.slip1 = s.slip; sp.slip2 = s.slip; }
  if (s.bounce_mode) { sp.mode |= dContactBounce; sp.bounce = s.bounce; sp.bounce_vel = s.bounce_vel; }

  // one contact joint per point; feedback for feet
  FootSensor* foot1 = foot_of(w, t1);
  FootSensor* foot2 = foot_of(w, t2);
  for (int i = 0; i < n; ++i) {
    contacts[static_cast<std::size_t>(i)].surface = sp;
    dJointID c = dJointCreateContact(pass.p.world, pass.p.contact_group, &contacts[static_cast<std::size_t>(i)]);
    dJointAttach(c, b1, b2);
    if (foot1 == nullptr && foot2 == nullptr) continue;
    dJointFeedback& fb = pass.p.feedback.emplace_back();
    dJointSetFeedback(c, &fb);
    const Eigen::Vector3d pos = vec_of(contacts[static_cast<std::size_t>(i)].geom.pos);
    if (foot1 != nullptr) foot1->contacts.push_back({&fb, true, pos});
    if (foot2 != nullptr) foot2->contacts.push_back({&fb, false, pos});
  }
}

// a robot that was never placed (by its init, a beam or the trainer) is still at the creation
// point, where every new robot appears
bool unplaced(const WorldImpl& w, dGeomID space) {
  const auto* tags = static_cast<const GeomTag*>(dGeomGetData(space));
  return !w.robot(tags[0].robot).placed;
}

void near_callback(void* data, dGeomID o1, dGeomID o2) {
  auto& pass = *static_cast<Pass*>(data);
  if (dGeomIsSpace(o1) != 0 || dGeomIsSpace(o2) != 0) {
    // two robots meet only when robot collisions are on, and only once both were placed.
    // NOTE: robots that join together all appear at the creation point; overlapping there,
    // every pair of their parts would touch and the exact solver's cost (cubic in the contacts)
    // would stall the world. No client relies on robots meeting before they are placed.
    if (is_robot_space(o1) && is_robot_space(o2) &&
        (!pass.w.options.robot_collisions || unplaced(pass.w, o1) || unplaced(pass.w, o2)))
      return;
    dSpaceCollide2(o1, o2, data, &near_callback);
    return;
  }
  collide_geoms(pass, o1, o2);
}

}  // namespace

void collide(WorldImpl& w, Partition& p) {
  Pass pass{w, p};
  dSpaceCollide(p.space, &pass, &near_callback);
}

}  // namespace gs::sim::physics::detail
