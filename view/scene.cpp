#include "view/scene.hpp"

#include <Eigen/Geometry>
#include <cctype>
#include <string>

namespace gs::view {

namespace {

constexpr proto::Transform kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

// one mesh found in the graph: the body it stands for, its body frame and its materials
struct FoundMesh {
  std::string body;  // "" for the ball
  int type = 0;
  proto::Transform world{};
  const std::vector<std::string>* materials = nullptr;
};

const std::vector<std::string>* materials_of(const proto::SceneNode& leaf) {
  for (const auto& p : leaf.props)
    if (p.name == "resetMaterials") return &p.args;
  return nullptr;
}

bool zero_translation(const proto::Transform& t) { return t[12] == 0.0 && t[13] == 0.0 && t[14] == 0.0; }

// NOTE: rcssserver3d nests a robot as (agent root TRF (body TRF (mesh)) ...) and for some meshes
// (torso, head) puts one more TRF between the body and the mesh: a pure rotation from the .obj
// file's axes to the body's. gaitswarm-sim writes each body as a top-level (TRF (mesh)) with the
// body's own frame. The body frame is therefore the frame above such an alignment node: a TRF
// below another TRF, with zero translation and the mesh as its only child. A body TRF never has
// zero translation (it is relative to the agent root, which is the world origin).
void emit_mesh(const proto::SceneNode& leaf, const proto::SceneNode* parent, const proto::Transform& above, int depth,
               const proto::Transform& world, std::vector<FoundMesh>& out) {
  const std::string_view mesh = leaf.mesh();
  const proto::Transform own = leaf.transform ? proto::multiply(world, *leaf.transform) : world;
  if (mesh == "models/soccerball.obj") {
    out.push_back({"", 0, own, nullptr});
    return;
  }
  FoundMesh m;
  m.body = body_of_mesh(mesh, &m.type);
  if (m.body.empty()) return;
  const bool alignment = parent && parent->transform && depth >= 2 && zero_translation(*parent->transform) &&
                         parent->children.size() == 1 && !leaf.transform;
  m.world = alignment ? above : own;
  m.materials = materials_of(leaf);
  out.push_back(std::move(m));
}

// `above` is the world transform of the node's parent, `trf_depth` the TRFs above the node
void visit(const proto::SceneNode& node, const proto::Transform& above, int trf_depth, std::vector<FoundMesh>& out) {
  const proto::Transform world = node.transform ? proto::multiply(above, *node.transform) : above;
  const int depth = trf_depth + (node.transform ? 1 : 0);
  for (const auto& child : node.children) {
    if (child.mesh().empty()) visit(child, world, depth, out);
    else emit_mesh(child, &node, above, depth, world, out);
  }
}

// side and number from materials such as matNum3 matLeft (rcssserver3d: matNum matTeam before init)
void read_materials(const std::vector<std::string>* materials, RobotView& robot) {
  if (!materials) return;
  for (const auto& m : *materials) {
    if (m == "matLeft") robot.side = "left";
    if (m == "matRight") robot.side = "right";
    if (m.size() > 6 && m.compare(0, 6, "matNum") == 0) {
      int n = 0;
      bool digits = true;
      for (std::size_t i = 6; i < m.size() && digits; ++i) {
        digits = std::isdigit(static_cast<unsigned char>(m[i])) != 0;
        if (digits && n < 1000) n = 10 * n + (m[i] - '0');
      }
      if (digits) robot.unum = n;
    }
  }
}

BodyPose pose_of(const std::string& body, const proto::Transform& t) {
  return BodyPose{body, {t[12], t[13], t[14]}, quaternion_of(t)};
}

// a robot from the meshes of one group whose torso is `found[torso]`
RobotView robot_from(const std::vector<FoundMesh>& found, std::size_t torso) {
  RobotView r;
  r.type = found[torso].type;
  read_materials(found[torso].materials, r);
  r.bodies.push_back(pose_of(found[torso].body, found[torso].world));
  return r;
}

}  // namespace

std::string body_of_mesh(std::string_view mesh, int* type) {
  constexpr std::string_view prefix = "models/", suffix = ".obj";
  if (mesh.size() <= prefix.size() + suffix.size() || mesh.substr(0, prefix.size()) != prefix ||
      mesh.substr(mesh.size() - suffix.size()) != suffix)
    return "";
  std::string_view stem = mesh.substr(prefix.size(), mesh.size() - prefix.size() - suffix.size());
  // the digits at the end: the robot type of naobody<T>, the variant of lshank0 / lupperarm0
  std::size_t end = stem.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  const std::string_view base = stem.substr(0, end), digits = stem.substr(end);
  if (base == "naobody") {
    if (type) *type = digits.empty() || digits.size() > 1 ? 0 : digits[0] - '0';
    return "torso";
  }
  if (base == "naohead") return "head";
  for (std::string_view part : {"upperarm", "lowerarm", "thigh", "shank", "foot", "toe"}) {
    if (base.size() == part.size() + 1 && (base[0] == 'l' || base[0] == 'r') && base.substr(1) == part)
      return std::string(base);
  }
  return "";
}

std::array<double, 4> quaternion_of(const proto::Transform& t) {
  Eigen::Matrix3d r;
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) r(row, c) = t[static_cast<std::size_t>(4 * c + row)];
  Eigen::Quaterniond q(r);
  q.normalize();
  return {q.x(), q.y(), q.z(), q.w()};
}

SceneView scene_of(const proto::SceneGraph& graph) {
  SceneView v;
  for (const auto& top : graph.nodes) {
    // every mesh under this top-level node, with its body frame
    std::vector<FoundMesh> found;
    if (top.mesh().empty()) visit(top, kIdentity, 0, found);
    else emit_mesh(top, nullptr, kIdentity, 0, kIdentity, found);

    std::size_t torsos = 0, torso = 0;
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (found[i].body.empty()) {
        v.ball = std::array<double, 3>{found[i].world[12], found[i].world[13], found[i].world[14]};
      } else if (found[i].body == "torso") {
        ++torsos;
        torso = i;
      }
    }
    if (torsos == 1) {
      // rcssserver3d: one top-level node per robot
      RobotView r = robot_from(found, torso);
      for (std::size_t i = 0; i < found.size(); ++i) {
        if (i == torso || found[i].body.empty()) continue;
        if (r.side.empty() || r.unum == 0) read_materials(found[i].materials, r);
        r.bodies.push_back(pose_of(found[i].body, found[i].world));
      }
      v.robots.push_back(std::move(r));
      continue;
    }
    // gaitswarm-sim: bodies side by side; a torso starts a robot, other bodies join the robot
    // with the same side and number, else the last one started
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (found[i].body.empty()) continue;
      if (found[i].body == "torso") {
        v.robots.push_back(robot_from(found, i));
        continue;
      }
      if (v.robots.empty()) continue;
      RobotView key;
      read_materials(found[i].materials, key);
      RobotView* owner = &v.robots.back();
      for (auto it = v.robots.rbegin(); it != v.robots.rend(); ++it) {
        if (!key.side.empty() && key.unum != 0 && it->side == key.side && it->unum == key.unum) {
          owner = &*it;
          break;
        }
      }
      owner->bodies.push_back(pose_of(found[i].body, found[i].world));
    }
  }
  return v;
}

// ---- SceneTracker ------------------------------------------------------------------------------

namespace {
std::size_t count_transforms(const std::vector<proto::SceneNode>& nodes) {
  std::size_t n = 0;
  for (const auto& node : nodes) n += (node.transform ? 1 : 0) + count_transforms(node.children);
  return n;
}
}  // namespace

void SceneTracker::reset() {
  graph_.reset();
  play_modes_.clear();
  view_ = SceneView{};
  dirty_ = true;
  messages_ = 0;
  last_error_.clear();
  graph_transforms_ = 0;
  updates_seen_ = 0;
  updates_complete_ = true;
}

void SceneTracker::apply_header(const proto::EnvironmentHeader& h) {
  auto set = [&](std::string_view name, double& field) {
    if (auto v = h.setting(name)) field = *v;
  };
  set("FieldLength", view_.field.length);
  set("FieldWidth", view_.field.width);
  set("GoalWidth", view_.field.goal_width);
  set("GoalDepth", view_.field.goal_depth);
  set("GoalHeight", view_.field.goal_height);
  set("BallRadius", view_.field.ball_radius);
  if (!h.play_modes.empty()) play_modes_ = h.play_modes;
  if (h.team_left) view_.team_left = *h.team_left;
  if (h.team_right) view_.team_right = *h.team_right;
  if (h.time) view_.time = *h.time;
  if (h.score_left) view_.score_left = *h.score_left;
  if (h.score_right) view_.score_right = *h.score_right;
  if (h.play_mode) {
    const int m = *h.play_mode;
    view_.play_mode = m >= 0 && static_cast<std::size_t>(m) < play_modes_.size()
                          ? play_modes_[static_cast<std::size_t>(m)]
                          : "play mode " + std::to_string(m);
  }
}

FeedResult SceneTracker::feed(const proto::MonitorMessage& message) {
  if (message.scene && !message.scene->full) {
    if (!graph_) {
      last_error_ = "an update (RDS) came before any full state (RSG)";
      return FeedResult::need_full_state;
    }
    if (auto e = proto::apply_scene_update(*graph_, *message.scene)) {
      last_error_ = e->message();
      return FeedResult::need_full_state;
    }
    ++updates_seen_;
    updates_complete_ = updates_complete_ && count_transforms(message.scene->nodes) == graph_transforms_;
  } else if (message.scene) {
    graph_ = *message.scene;
    graph_transforms_ = count_transforms(graph_->nodes);
  }
  apply_header(message.header);
  dirty_ = true;
  ++messages_;
  return message.scene ? FeedResult::applied : FeedResult::no_scene;
}

const SceneView& SceneTracker::view() {
  if (!dirty_) return view_;
  dirty_ = false;
  if (graph_) {
    SceneView poses = scene_of(*graph_);
    view_.ball = poses.ball;
    view_.robots = std::move(poses.robots);
    for (auto& r : view_.robots) r.team = r.side == "left" ? view_.team_left : r.side == "right" ? view_.team_right : "";
  } else {
    view_.ball.reset();
    view_.robots.clear();
  }
  return view_;
}

}  // namespace gs::view
