#include "sim_server/physics/sim_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gs::sim {
namespace {

// SimSpark mixes in float: a value both sides define is averaged, one side's value is taken
float mix_value(float a, bool has_a, float b, bool has_b) {
  if (has_a && has_b) return (a + b) / 2.0f;
  return has_a ? a : b;
}

SurfaceSide robot_side_from(const model::ContactParams& c) {
  SurfaceSide s;
  s.soft_erp_mode = true;
  s.soft_erp = c.soft_erp;
  s.soft_cfm_mode = true;
  s.soft_cfm = c.soft_cfm;
  s.slip_mode = true;
  s.slip = c.slip;
  s.bounce_mode = c.bounce_mode;
  s.bounce = c.bounce;
  s.bounce_vel = c.min_bounce_vel;
  return s;
}

void add_goal(FieldModel& f, double sign) {
  // goal.rsg: posts, back wall and top plate around a box centred behind the goal line
  const double bar = 0.04;
  const double cx = sign * (f.length / 2.0 + f.goal_depth / 2.0);
  const double cz = f.goal_height / 2.0;
  const double half_w = f.goal_width / 2.0;
  f.goal_boxes.push_back({{cx, -(half_w + bar / 2.0), cz}, {f.goal_depth, bar, f.goal_height}});
  f.goal_boxes.push_back({{cx, half_w + bar / 2.0, cz}, {f.goal_depth, bar, f.goal_height}});
  f.goal_boxes.push_back({{cx + sign * (f.goal_depth / 2.0 - bar / 2.0), 0.0, cz}, {bar, f.goal_width, f.goal_height}});
  f.goal_boxes.push_back({{cx, 0.0, f.goal_height + bar / 2.0}, {f.goal_depth, f.goal_width + 2.0 * bar, bar}});
}

FieldModel make_field() {
  FieldModel f;
  // ground plane: soft ERP 0.2 and slip (its slip values stay at SimSpark's 5e-3 default)
  f.ground.soft_erp_mode = true;
  f.ground.soft_erp = 0.2;
  f.ground.slip_mode = true;
  f.ground.slip = 5e-3;
  // goal colliders get SimSpark's default ContactJointHandler: bounce only
  f.obstacle.bounce_mode = true;
  f.obstacle.bounce = 0.8;
  f.obstacle.bounce_vel = 2.0;
  add_goal(f, -1.0);
  add_goal(f, 1.0);

  // landmarks: corner flags on the ground, goal posts at the top of the goal
  const double hl = f.length / 2.0;
  const double hw = f.width / 2.0;
  const double gw = f.goal_width / 2.0;
  // NOTE: in the order the real server lists them in a See (G2R G1R .. F1L .. F1R F2R in its
  // recordings; where the recordings are silent, the same pattern for the other side)
  f.landmarks = {{"G2R", {hl, -gw, f.goal_height}}, {"G1R", {hl, gw, f.goal_height}},
                 {"G2L", {-hl, -gw, f.goal_height}}, {"G1L", {-hl, gw, f.goal_height}},
                 {"F1L", {-hl, hw, 0.0}},  {"F2L", {-hl, -hw, 0.0}}, {"F1R", {hl, hw, 0.0}}, {"F2R", {hl, -hw, 0.0}}};

  // lines, each from its begin to its end point, in the order soccer.rsg imports them (the real
  // server lists a See's lines in this scene order, and begins each line at its begin point):
  // halfway line, goal lines, side lines, right then left penalty area, then the centre circle
  // as 10 segments counterclockwise from (2, 0) (fieldring.rsg)
  // NOTE: soccer.rsg widens the penalty area by the goal: PenaltyWidth + GoalWidth = 3.9 + 2.1 m
  const double penalty_length = 1.8;
  const double px = hl - penalty_length;
  const double pw = (3.9 + f.goal_width) / 2.0;
  auto line = [&f](double x0, double y0, double x1, double y1) { f.lines.push_back({{x0, y0, 0.0}, {x1, y1, 0.0}}); };
  line(0.0, -hw, 0.0, hw);
  line(hl, -hw, hl, hw);
  line(-hl, -hw, -hl, hw);
  line(hl, hw, -hl, hw);
  line(hl, -hw, -hl, -hw);
  line(px, pw, px, -pw);
  line(px, pw, hl, pw);
  line(px, -pw, hl, -pw);
  line(-px, pw, -px, -pw);
  line(-px, pw, -hl, pw);
  line(-px, -pw, -hl, -pw);
  const double r = 2.0;
  for (int k = 0; k < 10; ++k) {
    const double a0 = 2.0 * std::numbers::pi * k / 10.0;
    const double a1 = 2.0 * std::numbers::pi * (k + 1) / 10.0;
    line(r * std::cos(a0), r * std::sin(a0), r * std::cos(a1), r * std::sin(a1));
  }
  return f;
}

BallModel make_ball() {
  BallModel b;
  // ball.rsg: bounce 0.8 above 0.8 m/s, slip 0.6, soft ERP 0.5, soft CFM 0.05 (this gives the
  // effective ball-ground values of server-facts.md: ERP 0.35, CFM 0.05, slip 0.3025)
  b.surface.bounce_mode = true;
  b.surface.bounce = 0.8;
  b.surface.bounce_vel = 0.8;
  b.surface.slip_mode = true;
  b.surface.slip = 0.6;
  b.surface.soft_erp_mode = true;
  b.surface.soft_erp = 0.5;
  b.surface.soft_cfm_mode = true;
  b.surface.soft_cfm = 0.05;
  return b;
}

}  // namespace

SurfaceMix mix_surfaces(const SurfaceSide& a, const SurfaceSide& b) {
  SurfaceMix m;
  auto f = [](double v) { return static_cast<float>(v); };
  m.soft_erp_mode = a.soft_erp_mode || b.soft_erp_mode;
  if (m.soft_erp_mode) m.soft_erp = mix_value(f(a.soft_erp), a.soft_erp_mode, f(b.soft_erp), b.soft_erp_mode);
  m.soft_cfm_mode = a.soft_cfm_mode || b.soft_cfm_mode;
  if (m.soft_cfm_mode) m.soft_cfm = mix_value(f(a.soft_cfm), a.soft_cfm_mode, f(b.soft_cfm), b.soft_cfm_mode);
  m.slip_mode = a.slip_mode || b.slip_mode;
  if (m.slip_mode) m.slip = mix_value(f(a.slip), a.slip_mode, f(b.slip), b.slip_mode);
  m.bounce_mode = a.bounce_mode || b.bounce_mode;
  if (m.bounce_mode) {
    m.bounce = mix_value(f(a.bounce), a.bounce_mode, f(b.bounce), b.bounce_mode);
    m.bounce_vel = mix_value(f(a.bounce_vel), a.bounce_mode, f(b.bounce_vel), b.bounce_mode);
  }
  return m;
}

const SurfaceSide& SimModel::robot_side(const std::string& key) const {
  for (std::size_t i = 0; i < robot_surface_keys.size(); ++i)
    if (robot_surface_keys[i] == key) return robot_surface[i];
  throw std::out_of_range("sim model: no robot contact parameters named '" + key + "'");
}

SimModel make_sim_model(const model::RobotModels& robots) {
  SimModel m;
  m.robots = robots;
  for (const auto& [key, params] : robots.contacts) {
    m.robot_surface_keys.push_back(key);
    m.robot_surface.push_back(robot_side_from(params));
  }
  for (const auto& t : robots.types) {
    if (t.bodies.empty()) throw std::invalid_argument("sim model: robot type " + std::to_string(t.id) + " has no bodies");
    if (t.body_index("head") < 0) throw std::invalid_argument("sim model: robot type " + std::to_string(t.id) + " has no head (camera) body");
    for (const auto& j : t.joints)
      if (!(j.max_speed > 0.0))
        throw std::invalid_argument("sim model: joint " + j.perceptor + " max speed " + std::to_string(j.max_speed) + " must be > 0");
  }
  m.field = make_field();
  m.ball = make_ball();
  return m;
}

}  // namespace gs::sim
