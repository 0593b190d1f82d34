#include "agent/walk/leg_kinematics.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gs::agent::walk {
namespace {

// model frame (x right, y forward, z up) -> torso frame (x forward, y left, z up)
Eigen::Vector3d to_torso(const Eigen::Vector3d& m) { return {m.y(), -m.x(), m.z()}; }

constexpr double axis_tol = 1e-3;  // the data prints 1/sqrt(2) with four digits
constexpr double limit_tol = 1e-9;

const char* leg_prefix(Side s) { return s == Side::left ? "llj" : "rlj"; }

// rotation about x, y, z by a
Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

// the (x, z) components of a vector, as the planar leg sees them
double ang_xz(const Eigen::Vector3d& v) { return std::atan2(v.z(), v.x()); }

// rotate the (x, z) part by theta about -y (the pitch axis direction)
Eigen::Vector3d pitch(const Eigen::Vector3d& v, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() - s * v.z(), v.y(), s * v.x() + c * v.z()};
}

Leg read_leg(const gs::model::RobotType& type, Side side) {
  Leg leg;
  for (int i = 0; i < 6; ++i) {
    const std::string name = leg_prefix(side) + std::to_string(i + 1);
    const int idx = type.joint_index(name);
    if (idx < 0) throw std::runtime_error("leg geometry: robot type " + std::to_string(type.id) + " has no joint " + name);
    const auto& j = type.joints[static_cast<std::size_t>(idx)];
    leg.joints[static_cast<std::size_t>(i)] = {name, to_torso(j.anchor), to_torso(j.axis).normalized(), j.min, j.max};
  }

  // the structure the closed form needs
  const auto& J = leg.joints;
  auto fail = [&](const std::string& joint, const std::string& what) {
    throw std::runtime_error("leg geometry: robot type " + std::to_string(type.id) + " joint " + joint + " " + what);
  };
  if ((J[1].anchor - J[0].anchor).norm() > 1e-9 || (J[2].anchor - J[0].anchor).norm() > 1e-9)
    fail(J[1].name, "does not meet the other hip axes in one point");
  if ((J[1].axis - Eigen::Vector3d::UnitX()).norm() > axis_tol) fail(J[1].name, "axis is not along x (roll)");
  if ((J[5].axis - Eigen::Vector3d::UnitX()).norm() > axis_tol) fail(J[5].name, "axis is not along x (roll)");
  for (int i : {2, 3, 4})
    if ((J[static_cast<std::size_t>(i)].axis + Eigen::Vector3d::UnitY()).norm() > axis_tol)
      fail(J[static_cast<std::size_t>(i)].name, "axis is not along -y (pitch)");
  if (std::abs(J[0].axis.x()) > axis_tol) fail(J[0].name, "axis is not perpendicular to x");

  // the sole centre: middle of the foot (and toe) bottom faces
  const std::string foot_name = side == Side::left ? "lfoot" : "rfoot";
  const std::string toe_name = side == Side::left ? "ltoe" : "rtoe";
  const int fi = type.body_index(foot_name);
  if (fi < 0) throw std::runtime_error("leg geometry: robot type " + std::to_string(type.id) + " has no body " + foot_name);
  double back = 1e9, front = -1e9, bottom = 1e9;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int bi : {fi, type.body_index(toe_name)}) {
    if (bi < 0) continue;
    const auto& b = type.bodies[static_cast<std::size_t>(bi)];
    const Eigen::Vector3d p = to_torso(b.pos);
    const double length = b.size.y(), height = b.size.z();
    back = std::min(back, p.x() - 0.5 * length);
    front = std::max(front, p.x() + 0.5 * length);
    bottom = std::min(bottom, p.z() - 0.5 * height);
    if (bi == fi) centre = p;
  }
  leg.sole = {0.5 * (back + front), centre.y(), bottom};
  return leg;
}

}  // namespace

LegGeometry LegGeometry::from_model(const gs::model::RobotType& type) {
  LegGeometry g;
  g.type_id_ = type.id;
  g.left_ = read_leg(type, Side::left);
  g.right_ = read_leg(type, Side::right);

  // sole size from the foot box (toes add length)
  const auto& foot = type.bodies.at(static_cast<std::size_t>(type.body_index("lfoot")));
  g.sole_width_ = foot.size.x();
  g.sole_length_ = foot.size.y() + (type.body_index("ltoe") >= 0 ? type.bodies[static_cast<std::size_t>(type.body_index("ltoe"))].size.y() : 0.0);

  // straightest allowed leg: pelvis above the ankle-pitch axis
  const auto& J = g.left_.joints;
  const Eigen::Vector3d thigh = J[0].anchor - J[3].anchor, shank = J[3].anchor - J[4].anchor;
  g.max_leg_height_ = (shank + pitch(thigh, -J[3].max)).norm();

  // the shoulder pitch hinges
  for (int a = 0; a < 2; ++a) {
    const int idx = type.joint_index(a == 0 ? "laj1" : "raj1");
    if (idx < 0) continue;
    const auto& j = type.joints[static_cast<std::size_t>(idx)];
    g.shoulders_[static_cast<std::size_t>(a)] = {to_torso(j.anchor), to_torso(j.axis).normalized()};
  }

  // mass points: each body moves with the last leg hinge above it, or with a shoulder pitch
  // (torso-fixed otherwise)
  for (std::size_t bi = 0; bi < type.bodies.size(); ++bi) {
    MassPoint m{type.bodies[bi].mass, to_torso(type.bodies[bi].pos), -1, 0};
    int body = static_cast<int>(bi);
    for (int guard = 0; guard < 64 && body > 0; ++guard) {
      const gs::model::Joint* parent_joint = nullptr;
      for (const auto& j : type.joints)
        if (j.child_body == body) parent_joint = &j;
      if (parent_joint == nullptr) break;
      const std::string& n = parent_joint->perceptor;
      if (n.size() == 4 && (n.rfind("llj", 0) == 0 || n.rfind("rlj", 0) == 0) && n[3] >= '1' && n[3] <= '6') {
        m.leg = n[0] == 'l' ? 0 : 1;
        m.link = n[3] - '1';
        break;
      }
      if (n == "laj1" || n == "raj1") m.arm = n[0] == 'l' ? 0 : 1;
      body = parent_joint->parent_body;
    }
    g.masses_.push_back(m);
    g.mass_ += m.mass;
  }
  return g;
}

Eigen::Isometry3d leg_fk(const LegGeometry& geometry, Side side, const LegAngles& q) {
  const Leg& leg = geometry.leg(side);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // product of exponentials, base to tip
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& j = leg.joints[i];
    const Eigen::Matrix3d r = Eigen::AngleAxisd(q[i], j.axis).toRotationMatrix();
    Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
    e.linear() = r;
    e.translation() = j.anchor - r * j.anchor;
    t = t * e;
  }
  Eigen::Isometry3d sole = Eigen::Isometry3d::Identity();
  sole.translation() = leg.sole;
  return t * sole;
}

Eigen::Vector3d LegGeometry::com(const LegAngles& left, const LegAngles& right, const std::array<double, 2>& arms) const {
  // partial products of exponentials per leg
  std::array<std::array<Eigen::Isometry3d, 6>, 2> link{};
  for (int l = 0; l < 2; ++l) {
    const Leg& leg = l == 0 ? left_ : right_;
    const LegAngles& q = l == 0 ? left : right;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; i < 6; ++i) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(q[i], leg.joints[i].axis).toRotationMatrix();
      Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
      e.linear() = r;
      e.translation() = leg.joints[i].anchor - r * leg.joints[i].anchor;
      t = t * e;
      link[static_cast<std::size_t>(l)][i] = t;
    }
  }
  std::array<Eigen::Isometry3d, 2> shoulder{};
  for (std::size_t a = 0; a < 2; ++a) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(arms[a], shoulders_[a].axis).toRotationMatrix();
    shoulder[a] = Eigen::Isometry3d::Identity();
    shoulder[a].linear() = r;
    shoulder[a].translation() = shoulders_[a].anchor - r * shoulders_[a].anchor;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& m : masses_) {
    Eigen::Vector3d p = m.pos;
    if (m.leg >= 0) p = link[static_cast<std::size_t>(m.leg)][static_cast<std::size_t>(m.link)] * m.pos;
    else if (m.arm >= 0) p = shoulder[static_cast<std::size_t>(m.arm)] * m.pos;
    sum += m.mass * p;
  }
  return sum / mass_;
}

IkResult leg_ik(const LegGeometry& geometry, Side side, const Eigen::Isometry3d& target) {
  const Leg& leg = geometry.leg(side);
  const auto& J = leg.joints;
  IkResult out;
  const Eigen::Vector3d hip = J[0].anchor, knee = J[3].anchor, ankle = J[4].anchor, roll = J[5].anchor;
  const Eigen::Matrix3d rd = target.linear();

  // ankle roll: the hip seen from the foot must lie in the leg's pitch plane
  const Eigen::Vector3d roll_point = target * (roll - leg.sole);
  const Eigen::Vector3d h_f = rd.transpose() * (hip - roll_point);
  const double d_y = hip.y() - roll.y();
  const double r = std::hypot(h_f.y(), h_f.z());
  double ratio = r > 0.0 ? d_y / r : 2.0;
  if (std::abs(ratio) > 1.0) {
    out.reachable = false;
    ratio = std::clamp(ratio, -1.0, 1.0);
  }
  // of the two roll solutions keep the one within +-90 degrees (the limits are inside it)
  double q6 = wrap_angle(std::acos(ratio) - std::atan2(h_f.z(), h_f.y()));
  if (std::abs(q6) > 0.5 * std::numbers::pi) q6 = wrap_angle(-std::acos(ratio) - std::atan2(h_f.z(), h_f.y()));

  // the ankle-pitch point, then the hip relative to it, in the ankle frame
  const Eigen::Vector3d h_a = rot_x(q6) * h_f;
  const Eigen::Vector3d v = h_a - (ankle - roll);

  // knee by the law of cosines (planar: x and z)
  const Eigen::Vector3d thigh = hip - knee, shank = knee - ankle;
  const double l1 = std::hypot(thigh.x(), thigh.z()), l2 = std::hypot(shank.x(), shank.z());
  const double d2 = v.x() * v.x() + v.z() * v.z();
  double c = (d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (c > 1.0 || c < -1.0) {
    out.reachable = false;
    c = std::clamp(c, -1.0, 1.0);
  }
  const double q4 = (ang_xz(thigh) - ang_xz(shank)) - std::acos(c);

  // ankle pitch by two atan2: v = pitch(shank + pitch(thigh, -q4), -q5)
  const Eigen::Vector3d w = shank + pitch(thigh, -q4);
  const double q5 = wrap_angle(ang_xz(w) - ang_xz(v));

  // hip: M = Rot(a1, q1) Rx(q2) Ry(-q3) = Rd Rx(-q6) Ry(q4 + q5); undo a1 = Rx(phi) z
  const Eigen::Matrix3d m = rd * rot_x(-q6) * Eigen::AngleAxisd(q4 + q5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double phi = std::atan2(-J[0].axis.y(), J[0].axis.z());
  const Eigen::Matrix3d n = rot_x(-phi) * m;  // = Rz(q1) Rx(q2 - phi) Ry(-q3)
  const double k = std::cos(phi) < 0.0 ? -1.0 : 1.0;  // branch with q2 near zero
  const double b = std::atan2(n(2, 1), k * std::hypot(n(0, 1), n(1, 1)));
  const double q1 = std::atan2(-k * n(0, 1), k * n(1, 1));
  const double c3 = std::atan2(-k * n(2, 0), k * n(2, 2));
  out.q = {wrap_angle(q1), wrap_angle(b + phi), wrap_angle(-c3), wrap_angle(q4), q5, wrap_angle(q6)};

  // limits
  for (std::size_t i = 0; i < 6; ++i) {
    if (out.q[i] < J[i].min - limit_tol || out.q[i] > J[i].max + limit_tol) {
      out.within_limits = false;
      out.limit_joint = static_cast<int>(i);
      break;
    }
  }
  return out;
}

}  // namespace gs::agent::walk
