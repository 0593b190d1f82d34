#include "sim_server/net/monitor_view.hpp"

#include <cstdio>

namespace gs::sim::net {
namespace {

// the settings the real server lists first, in its order (PROTOCOL.md, monitor.txt)
std::vector<std::pair<std::string, double>> settings(const physics::SimModel& model) {
  return {{"FieldLength", model.field.length},
          {"FieldWidth", model.field.width},
          {"FieldHeight", 40.0},
          {"GoalWidth", model.field.goal_width},
          {"GoalDepth", model.field.goal_depth},
          {"GoalHeight", model.field.goal_height},
          {"BorderSize", 0.0},
          {"FreeKickDistance", 2.0},
          {"WaitBeforeKickOff", 30.0},
          {"AgentRadius", 0.4},
          {"BallRadius", model.ball.radius},
          {"BallMass", model.ball.mass},
          {"RuleGoalPauseTime", 3.0},
          {"RuleKickInPauseTime", 1.0},
          {"RuleHalfTime", 300.0},
          {"PassModeMinOppBallDist", 1.0},
          {"PassModeDuration", 4.0},
          // ours: this server takes the trainer's (agent (unum N) (team T) (reset X Y ROT))
          {"TrainerReset", 1.0}};
}

std::vector<std::string> play_mode_names() {
  const auto& names = game::play_mode_names();
  return {names.begin(), names.end()};
}

proto::Transform transform(const physics::BodyState& b) {
  proto::Transform t{};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) t[static_cast<std::size_t>(4 * c + r)] = b.rot(r, c);
  t[12] = b.pos.x();
  t[13] = b.pos.y();
  t[14] = b.pos.z();
  t[15] = 1.0;
  return t;
}

proto::Transform identity() {
  proto::Transform t{};
  t[0] = t[5] = t[10] = t[15] = 1.0;
  return t;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// a TRF node carrying one mesh
proto::SceneNode mesh_node(const proto::Transform& t, const std::string& mesh, double scale,
                           std::vector<std::string> materials) {
  proto::SceneNode leaf;
  leaf.kind = "StaticMesh";
  leaf.props.push_back({"setVisible", {"1"}});
  leaf.props.push_back({"load", {mesh}});
  leaf.props.push_back({"sSc", {number(scale), number(scale), number(scale)}});
  if (!materials.empty()) leaf.props.push_back({"resetMaterials", std::move(materials)});
  proto::SceneNode trf;
  trf.kind = "TRF";
  trf.transform = t;
  trf.children.push_back(std::move(leaf));
  return trf;
}

// the mesh the real server draws for a body, or "" for bodies drawn as primitives
std::string body_mesh(const std::string& body, int type) {
  if (body == "torso") return "models/naobody" + std::to_string(type) + ".obj";
  if (body == "head") return "models/naohead.obj";
  if (body == "lupperarm" || body == "rupperarm" || body == "lshank" || body == "rshank")
    return "models/" + body + "0.obj";
  if (body == "llowerarm" || body == "rlowerarm" || body == "lthigh" || body == "rthigh" || body == "lfoot" ||
      body == "rfoot")
    return "models/" + body + ".obj";
  return "";
}

proto::SceneGraph scene(const physics::World& world, const physics::SimModel& model) {
  proto::SceneGraph g;
  g.full = true;
  g.nodes.push_back(mesh_node(identity(), "models/naosoccerfield.obj", 1.0, {}));
  g.nodes.push_back(mesh_node(transform(world.ball_state()), "models/soccerball.obj", model.ball.radius, {}));
  for (physics::RobotId id : world.robots()) {
    const auto& type = world.robot_model(id);
    const std::string side = world.robot_team(id) == physics::Team::left ? "matLeft" : "matRight";
    const std::string num = "matNum" + std::to_string(world.robot_unum(id));
    for (std::size_t b = 0; b < type.bodies.size(); ++b) {
      const std::string mesh = body_mesh(type.bodies[b].name, type.id);
      if (mesh.empty()) continue;
      g.nodes.push_back(
          mesh_node(transform(world.body_state(id, static_cast<int>(b))), mesh, 0.1, {num, side, "naowhite"}));
    }
  }
  return g;
}

// the same tree with transforms only, as RDS carries it
proto::SceneNode strip(const proto::SceneNode& n) {
  proto::SceneNode out;
  out.transform = n.transform;
  for (const auto& c : n.children) out.children.push_back(strip(c));
  return out;
}

proto::EnvironmentHeader header(const game::GameState& gs, const std::array<std::string, 2>& team_names, bool full,
                                const physics::SimModel& model) {
  proto::EnvironmentHeader h;
  if (full) {
    h.settings = settings(model);
    h.play_modes = play_mode_names();
    h.half = 1;
  }
  if (!team_names[0].empty()) h.team_left = team_names[0];
  if (!team_names[1].empty()) h.team_right = team_names[1];
  h.time = gs.game_time;
  h.score_left = gs.score_left;
  h.score_right = gs.score_right;
  h.play_mode = static_cast<int>(gs.play_mode);
  return h;
}

}  // namespace

proto::MonitorMessage monitor_full_state(const physics::World& world, const physics::SimModel& model,
                                         const game::GameState& game, const std::array<std::string, 2>& team_names) {
  proto::MonitorMessage m;
  m.header = header(game, team_names, true, model);
  m.scene = scene(world, model);
  return m;
}

proto::MonitorMessage monitor_update(const physics::World& world, const physics::SimModel& model,
                                     const game::GameState& game, const std::array<std::string, 2>& team_names) {
  proto::MonitorMessage m;
  m.header = header(game, team_names, false, model);
  const proto::SceneGraph full = scene(world, model);
  proto::SceneGraph update;
  update.full = false;
  for (const auto& n : full.nodes) update.nodes.push_back(strip(n));
  m.scene = std::move(update);
  return m;
}

}  // namespace gs::sim::net
