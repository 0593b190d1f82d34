#include "common/robot_model.hpp"
#include "common/units.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

namespace gs::embedded {
extern const char* const nao_model_json;
}

namespace gs::model {
namespace {

using nlohmann::json;

using units::deg;

// every read names the key that failed, with the path of objects it sits in
const json& at(const json& j, const char* key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) throw std::runtime_error("robot model: missing key '" + std::string(key) + "' in " + where);
  return *it;
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = at(j, key, where);
  if (!v.is_number()) throw std::runtime_error("robot model: '" + std::string(key) + "' in " + where + " is not a number");
  return v.get<double>();
}

Eigen::Vector3d vec3(const json& j, const char* key, const std::string& where) {
  const json& v = at(j, key, where);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw std::runtime_error("robot model: '" + std::string(key) + "' in " + where + " is not 3 numbers");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

std::string text_or_empty(const json& j, const char* key) {
  auto it = j.find(key);
  return (it != j.end() && it->is_string()) ? it->get<std::string>() : std::string();
}

Body parse_body(const json& j, const std::string& where) {
  Body b;
  b.name = at(j, "name", where).get<std::string>();
  const std::string w = where + " body " + b.name;
  const std::string shape = at(j, "shape", w).get<std::string>();
  b.mass = number(j, "mass", w);
  b.pos = vec3(j, "pos", w);
  if (shape == "box") {
    b.shape = Shape::box;
    b.size = vec3(j, "size", w);
  } else if (shape == "sphere") {
    b.shape = Shape::sphere;
    b.radius = number(j, "radius", w);
  } else if (shape == "capsule") {
    b.shape = Shape::capsule;
    b.radius = number(j, "radius", w);
    b.length = number(j, "length", w);
    if (text_or_empty(j, "capsule_axis") != "z") throw std::runtime_error("robot model: " + w + " capsule axis is not z");
  } else {
    throw std::runtime_error("robot model: " + w + " has unknown shape '" + shape + "'");
  }
  if (!(b.mass > 0.0)) throw std::runtime_error("robot model: " + w + " mass must be positive");
  b.collider = j.value("collider", false);
  b.collider_name = text_or_empty(j, "collider_name");
  b.contact = text_or_empty(j, "contact_params");
  b.frp = text_or_empty(j, "frp");
  if (auto it = j.find("not_collide_with"); it != j.end())
    for (const auto& n : *it) b.not_collide_with.push_back(n.get<std::string>());
  return b;
}

Joint parse_joint(const json& j, const RobotType& type, const std::string& where) {
  Joint jt;
  jt.perceptor = at(j, "perceptor", where).get<std::string>();
  const std::string w = where + " joint " + jt.perceptor;
  jt.effector = at(j, "effector", w).get<std::string>();
  jt.parent = at(j, "parent", w).get<std::string>();
  jt.child = at(j, "child", w).get<std::string>();
  jt.parent_body = type.body_index(jt.parent);
  jt.child_body = type.body_index(jt.child);
  if (jt.parent_body < 0 || jt.child_body < 0) throw std::runtime_error("robot model: " + w + " names an unknown body");
  jt.anchor = vec3(j, "anchor", w);
  jt.axis = vec3(j, "axis", w);
  if (jt.axis.norm() < 0.5) throw std::runtime_error("robot model: " + w + " axis is not a direction");
  jt.axis.normalize();  // the data prints 1/sqrt(2) with four digits
  jt.min = number(j, "min_deg", w) * deg;
  jt.max = number(j, "max_deg", w) * deg;
  jt.max_speed = number(j, "max_speed_rad_s", w);
  if (!(jt.min < jt.max)) throw std::runtime_error("robot model: " + w + " has min >= max");
  return jt;
}

ContactParams parse_contact(const std::string& name, const json& j) {
  const std::string w = "contact_params " + name;
  ContactParams c;
  c.name = name;
  c.bounce_mode = j.value("bounce_mode", false);
  c.bounce = j.value("bounce", 0.0);
  c.min_bounce_vel = j.value("min_bounce_vel", 0.0);
  c.soft_erp = number(j, "soft_erp", w);
  c.soft_cfm = number(j, "soft_cfm", w);
  c.slip = number(j, "slip", w);
  return c;
}

}  // namespace

int RobotType::body_index(std::string_view name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotType::joint_index(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].perceptor == name || joints[i].effector == name) return static_cast<int>(i);
  return -1;
}

const RobotType& RobotModels::type(int id) const {
  if (id < 0 || id >= static_cast<int>(types.size()))
    throw std::out_of_range("robot type " + std::to_string(id) + " does not exist (0.." + std::to_string(types.size() - 1) + ")");
  return types[static_cast<std::size_t>(id)];
}

RobotModels parse_robot_models(std::string_view json_text) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(std::string("robot model: not valid JSON: ") + e.what());
  }
  RobotModels m;

  // shared parameters
  const json& jd = at(root, "joint_defaults", "model");
  m.joint.max_force = number(jd, "max_motor_force_FMax", "joint_defaults");
  m.joint.cfm = number(jd, "CFM", "joint_defaults");
  m.joint.stop_cfm = number(jd, "stop_CFM", "joint_defaults");
  m.joint.stop_erp = number(jd, "stop_ERP", "joint_defaults");
  m.joint.fudge_factor = number(jd, "fudge_factor", "joint_defaults");
  m.joint.stop_bounce = number(jd, "stop_bounce", "joint_defaults");
  for (const auto& [name, c] : at(root, "contact_params", "model").items()) m.contacts[name] = parse_contact(name, c);
  const json& drag = at(root, "drag", "model");
  m.drag.linear = number(drag, "linear", "drag");
  m.drag.angular = number(drag, "angular", "drag");
  m.creation_pos = vec3(at(root, "frame", "model"), "torso_creation_pos_world", "frame");

  // robot types, in id order
  for (const auto& jt : at(root, "types", "model")) {
    RobotType t;
    t.id = static_cast<int>(number(jt, "robot_type", "types[]"));
    const std::string w = "type " + std::to_string(t.id);
    if (t.id != static_cast<int>(m.types.size())) throw std::runtime_error("robot model: " + w + " is out of order");
    for (const auto& jb : at(jt, "bodies", w)) t.bodies.push_back(parse_body(jb, w));
    if (t.bodies.empty() || t.bodies.front().name != "torso") throw std::runtime_error("robot model: " + w + " must list the torso first");
    for (const auto& b : t.bodies)
      if (!b.contact.empty() && !m.contacts.contains(b.contact))
        throw std::runtime_error("robot model: " + w + " body " + b.name + " names unknown contact_params '" + b.contact + "'");
    for (const auto& jj : at(jt, "joints", w)) t.joints.push_back(parse_joint(jj, t, w));
    t.total_mass = number(jt, "total_mass", w);
    t.com_zero_pose = vec3(jt, "com_rel_torso_zero_pose", w);
    t.torso_height_standing = number(jt, "torso_center_height_standing_straight", w);
    t.head_top_above_torso = number(jt, "head_top_above_torso_center", w);
    const json& tp = at(jt, "type_params", w);
    t.use_toe = tp.value("UseToe", false);
    t.toe_length = tp.value("ToeLength", 0.0);
    m.types.push_back(std::move(t));
  }
  if (m.types.empty()) throw std::runtime_error("robot model: no robot types");
  return m;
}

const RobotModels& nao_models() {
  static const RobotModels models = parse_robot_models(embedded::nao_model_json);
  return models;
}

}  // namespace gs::model
