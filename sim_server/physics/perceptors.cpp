// The proprioceptive perceptors as rcssserver3d computes them: HingePerceptor (HJ),
// GyroRatePerceptor (GYR), Accelerometer (ACC, sampled before the physics step), the
// ForceResistancePerceptor (FRP) of each foot and the time; vision every third cycle.
#include "sim_server/physics/detail/world_impl.hpp"

#include <cmath>

namespace gs::sim::physics::detail {
namespace {

// FRP: total force and its force-weighted centre, in the foot frame; when the feedback is all
// zero (the foot's island asleep) the last values are reported again
std::optional<ForceSense> read_foot(const Robot& r, FootSensor& f) {
  if (f.contacts.empty()) {
    f.last_centre.setZero();
    f.last_force.setZero();
    return std::nullopt;
  }
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double weight = 0.0;
  for (const FootContact& c : f.contacts) {
    const dReal* fv = c.foot_is_body1 ? c.feedback->f1 : c.feedback->f2;
    const Eigen::Vector3d fc = vec_of(fv);
    force += fc;
    centre += c.pos * fc.norm();
    weight += fc.norm();
  }
  if (weight != 0.0) {
    dBodyID b = r.bodies[static_cast<std::size_t>(f.body)];
    const Eigen::Matrix3d rt = rot_of(b).transpose();
    f.last_centre = rt * (centre / weight - vec_of(dBodyGetPosition(b)));
    f.last_force = rt * force;
  }
  return ForceSense{f.name, f.last_centre, f.last_force};
}

}  // namespace

void sense_acc(WorldImpl& w) {
  // Accelerometer: R^T((v - v_prev)/dt - g) from the torso velocity left by the last step, read
  // before this step's beams and moves zero it (a robot beamed every cycle reads about g, not
  // exactly g, and the cycle after a skipped step reads about 2 g, as on the real server)
  const double dt = w.model->world.step;
  const double k = w.model->world.acc_filter;
  for (auto& [id, r] : w.robots) {
    dBodyID torso = r.bodies[0];
    const Eigen::Vector3d vel = vec_of(dBodyGetLinearVel(torso));
    const Eigen::Vector3d raw = rot_of(torso).transpose() * ((vel - r.acc_last_vel) / dt - w.model->world.gravity);
    r.acc = k * r.acc + (1.0 - k) * raw;
    r.acc_last_vel = vel;
  }
}

void sense_before_physics(WorldImpl& w, Partition& part, bool awake) {
  // FRP collects this step's contacts (asleep, the feet keep the last ones)
  if (!awake) return;
  for (RobotId id : part.robots)
    for (FootSensor& f : w.robot(id).feet) f.contacts.clear();
  part.feedback.clear();
}

void sense_after_physics(WorldImpl& w, Partition& part) {
  for (RobotId id : part.robots) {
    Robot& r = w.robot(id);
    Perception& p = r.perception;
    p.time = w.clock_reading();
    // HJ
    for (std::size_t j = 0; j < r.joints.size(); ++j) p.joint_angles[j] = dJointGetHingeAngle(r.joints[j]);
    // GYR and ACC, torso frame
    dBodyID torso = r.bodies[0];
    p.gyro = rot_of(torso).transpose() * vec_of(dBodyGetAngularVel(torso));
    p.acc = r.acc;
    // FRP
    p.frp.clear();
    for (FootSensor& f : r.feet)
      if (auto s = read_foot(r, f)) p.frp.push_back(*s);
  }
}

void sense_vision(WorldImpl& w) {
  const auto interval = static_cast<std::uint64_t>(w.model->vision.interval_cycles);
  for (auto& [id, r] : w.robots) {
    ++r.steps;
    const auto phase = static_cast<std::uint64_t>(w.options.vision_phase);
    if ((r.steps + 1 + phase) % interval == 0) r.perception.vision = see(w, r);
    else r.perception.vision.reset();
  }
}

}  // namespace gs::sim::physics::detail
