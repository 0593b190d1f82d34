// Trainer commands and the environment header of proto/monitor_messages.hpp; the scene graph
// half is in scene_graph.cpp.
#include "proto/monitor_messages.hpp"

#include "proto/detail/fields.hpp"
#include "proto/units.hpp"

namespace gs::proto {

using detail::error_at;

namespace detail {
// scene_graph.cpp
Result<SceneNode> parse_scene_node(SexpNode nd, std::string_view path);
void append_scene_node(std::string& out, const SceneNode& node);
}  // namespace detail

namespace {

Result<Side> parse_team(SexpNode atom, std::string_view field) {
  if (atom.is_atom()) {
    std::string_view t = atom.text();
    if (t == "Left" || t == "left") return Side::left;
    if (t == "Right" || t == "right") return Side::right;
  }
  return error_at(atom, field, "expected Left or Right");
}

std::string_view team_name(Side t) { return t == Side::left ? "Left" : "Right"; }

// ---- trainer commands -------------------------------------------------------------------------

Result<TrainerCommand> parse_agent(SexpNode root) {
  AgentCommand c;
  bool have_unum = false;
  bool have_team = false;
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    SexpNode item = *it;
    std::string_view h = item.head();
    if (h == "unum") {
      auto u = detail::read_integer(item, "agent.unum");
      if (!u) return u.error();
      c.unum = u.value();
      have_unum = true;
    } else if (h == "team") {
      if (item.size() != 2) return error_at(item, "agent.team", "expected (team Left|Right)");
      auto t = parse_team(item[1], "agent.team");
      if (!t) return t.error();
      c.team = t.value();
      have_team = true;
    } else if (h == "pos") {
      auto p = detail::read_vec3(item, "agent.pos");
      if (!p) return p.error();
      c.pos = p.value();
    } else if (h == "move") {
      if (item.size() != 5) return error_at(item, "agent.move", "expected (move X Y Z ROT)");
      AgentMove m;
      auto it2 = item.begin();
      for (int i = 0; i < 4; ++i) {
        ++it2;
        auto v = (*it2).to_double("agent.move");
        if (!v) return v.error();
        if (i < 3) {
          m.pos[static_cast<std::size_t>(i)] = v.value();
        } else {
          m.yaw = deg_to_rad(v.value());
        }
      }
      c.move = m;
    } else if (h == "reset") {
      if (item.size() != 4) return error_at(item, "agent.reset", "expected (reset X Y ROT)");
      std::array<double, 3> v{};
      auto it2 = item.begin();
      for (std::size_t i = 0; i < 3; ++i) {
        ++it2;
        auto n = (*it2).to_double("agent.reset");
        if (!n) return n.error();
        v[i] = n.value();
      }
      c.reset = AgentReset{v[0], v[1], deg_to_rad(v[2])};
    } else {
      return error_at(item, "agent", "expected (unum N), (team T), (pos X Y Z), (move X Y Z ROT) or (reset X Y ROT)");
    }
  }
  if (!have_unum) return error_at(root, "agent.unum", "missing");
  if (!have_team) return error_at(root, "agent.team", "missing");
  return TrainerCommand{c};
}

Result<TrainerCommand> parse_ball(SexpNode root) {
  BallCommand c;
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    std::string_view h = (*it).head();
    if (h != "pos" && h != "vel") return error_at(*it, "ball", "expected (pos X Y Z) or (vel X Y Z)");
    auto v = detail::read_vec3(*it, h == "pos" ? "ball.pos" : "ball.vel");
    if (!v) return v.error();
    (h == "pos" ? c.pos : c.vel) = v.value();
  }
  if (!c.pos && !c.vel) return error_at(root, "ball", "expected (pos X Y Z) or (vel X Y Z)");
  return TrainerCommand{c};
}

Result<TrainerCommand> parse_score(SexpNode root) {
  ScoreCommand c;
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    std::string_view h = (*it).head();
    if (h != "left" && h != "right") return error_at(*it, "score", "expected (left N) or (right N)");
    auto v = detail::read_integer(*it, h == "left" ? "score.left" : "score.right");
    if (!v) return v.error();
    (h == "left" ? c.left : c.right) = v.value();
  }
  return TrainerCommand{c};
}

Result<TrainerCommand> parse_trainer_command(SexpNode root) {
  std::string_view h = root.head();
  const std::size_t n = root.size();
  if (h == "agent") return parse_agent(root);
  if (h == "ball") return parse_ball(root);
  if (h == "score") return parse_score(root);
  if (h == "playMode") {
    if (n != 2 || !root[1].is_atom()) return error_at(root, "playMode", "expected (playMode NAME)");
    return TrainerCommand{PlayModeCommand{std::string(root[1].text())}};
  }
  if (h == "kickOff") {
    if (n != 2) return error_at(root, "kickOff", "expected (kickOff Left|Right)");
    auto t = parse_team(root[1], "kickOff");
    if (!t) return t.error();
    return TrainerCommand{KickOffCommand{t.value()}};
  }
  if (h == "time") {
    if (n != 2) return error_at(root, "time", "expected (time T)");
    auto t = root[1].to_double("time");
    if (!t) return t.error();
    return TrainerCommand{SetTimeCommand{t.value()}};
  }
  if (n == 1 && h == "dropBall") return TrainerCommand{DropBallCommand{}};
  if (n == 1 && h == "killsim") return TrainerCommand{KillSimCommand{}};
  if (n == 1 && h == "reqfullstate") return TrainerCommand{ReqFullStateCommand{}};
  return TrainerCommand{UnknownTrainerCommand{SexpTree::copy_of(root)}};
}

void append_vec3_decimal(std::string& out, const Vec3& v) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (i > 0) out.push_back(' ');
    detail::append_decimal6(out, v[i]);
  }
}

}  // namespace

Result<std::vector<TrainerCommand>> parse_trainer_commands(std::string_view text, const SexpLimits& limits) {
  SexpTree tree;
  if (auto e = parse_sexp_into(text, tree, limits)) return std::move(*e);
  std::vector<TrainerCommand> out;
  for (SexpNode root : tree.roots()) {
    auto c = parse_trainer_command(root);
    if (!c) return c.error();
    out.push_back(std::move(c).value());
  }
  return out;
}

void format_trainer_command(const TrainerCommand& command, std::string& out) {
  struct Writer {
    std::string& out;
    void operator()(const AgentCommand& c) const {
      out += "(agent (unum ";
      detail::append_int(out, c.unum);
      out += ") (team ";
      out += team_name(c.team);
      out.push_back(')');
      if (c.move) {
        out += " (move ";
        append_vec3_decimal(out, c.move->pos);
        out.push_back(' ');
        detail::append_decimal6(out, rad_to_deg(c.move->yaw));
        out.push_back(')');
      }
      if (c.pos) {
        out += " (pos ";
        append_vec3_decimal(out, *c.pos);
        out.push_back(')');
      }
      if (c.reset) {
        out += " (reset ";
        detail::append_decimal6(out, c.reset->x);
        out.push_back(' ');
        detail::append_decimal6(out, c.reset->y);
        out.push_back(' ');
        detail::append_decimal6(out, rad_to_deg(c.reset->yaw));
        out.push_back(')');
      }
      out.push_back(')');
    }
    void operator()(const BallCommand& c) const {
      out += "(ball";
      if (c.pos) {
        out += " (pos ";
        append_vec3_decimal(out, *c.pos);
        out.push_back(')');
      }
      if (c.vel) {
        out += " (vel ";
        append_vec3_decimal(out, *c.vel);
        out.push_back(')');
      }
      out.push_back(')');
    }
    void operator()(const PlayModeCommand& c) const {
      detail::require_atom_text(c.mode, "play mode");
      out += "(playMode ";
      out += c.mode;
      out.push_back(')');
    }
    void operator()(const KickOffCommand& c) const {
      out += "(kickOff ";
      out += team_name(c.team);
      out.push_back(')');
    }
    void operator()(const DropBallCommand&) const { out += "(dropBall)"; }
    void operator()(const KillSimCommand&) const { out += "(killsim)"; }
    void operator()(const ReqFullStateCommand&) const { out += "(reqfullstate)"; }
    void operator()(const SetTimeCommand& c) const {
      out += "(time ";
      detail::append_decimal6(out, c.time);
      out.push_back(')');
    }
    void operator()(const ScoreCommand& c) const {
      out += "(score (left ";
      detail::append_int(out, c.left);
      out += ")(right ";
      detail::append_int(out, c.right);
      out += "))";
    }
    void operator()(const UnknownTrainerCommand& c) const { print_sexp(c.tree, out); }
  };
  std::visit(Writer{out}, command);
}

std::string format_trainer_commands(const std::vector<TrainerCommand>& commands) {
  std::string out;
  for (const auto& c : commands) format_trainer_command(c, out);
  return out;
}

// ---- environment header ---------------------------------------------------------------------

std::optional<double> EnvironmentHeader::setting(std::string_view name) const {
  for (const auto& [key, value] : settings) {
    if (key == name) return value;
  }
  return std::nullopt;
}

namespace {

std::optional<Error> parse_header(SexpNode list, EnvironmentHeader& h) {
  if (!list.is_list()) return error_at(list, "header", "expected the environment header list");
  for (SexpNode item : list) {
    std::string_view k = item.head();
    int n = 0;
    Result<int> ri = 0;
    if (k.empty()) return error_at(item, "header", "expected (NAME VALUE ...)");
    if (k == "play_modes") {
      h.play_modes.clear();
      for (auto it = ++item.begin(); it != item.end(); ++it) {
        if (!(*it).is_atom()) return error_at(*it, "header.play_modes", "expected a name, got a list");
        h.play_modes.emplace_back((*it).text());
      }
      continue;
    }
    if (k == "team_left" || k == "team_right") {
      auto t = detail::read_atom(item, k);
      if (!t) return t.error();
      (k == "team_left" ? h.team_left : h.team_right) = std::string(t.value());
      continue;
    }
    if (k == "time") {
      auto t = detail::read_number(item, "header.time");
      if (!t) return t.error();
      h.time = t.value();
      continue;
    }
    std::optional<int>* slot = k == "half"          ? &h.half
                               : k == "score_left"  ? &h.score_left
                               : k == "score_right" ? &h.score_right
                               : k == "play_mode"   ? &h.play_mode
                                                    : nullptr;
    if (slot != nullptr) {
      ri = detail::read_integer(item, "header." + std::string(k));
      if (!ri) return ri.error();
      n = ri.value();
      *slot = n;
      continue;
    }
    if (item.size() == 2 && item[1].is_atom()) {
      auto v = item[1].to_double("header." + std::string(k));
      if (v) {
        h.settings.emplace_back(std::string(k), v.value());
        continue;
      }
    }
    h.unknown.push_back(SexpTree::copy_of(item));
  }
  return std::nullopt;
}

void append_header(std::string& out, const EnvironmentHeader& h) {
  out.push_back('(');
  for (const auto& [key, value] : h.settings) {
    detail::require_atom_text(key, "header setting");
    out.push_back('(');
    out += key;
    out.push_back(' ');
    detail::append_g(out, value);
    out.push_back(')');
  }
  if (!h.play_modes.empty()) {
    out += "(play_modes";
    for (const auto& m : h.play_modes) {
      detail::require_atom_text(m, "play mode");
      out.push_back(' ');
      out += m;
    }
    out.push_back(')');
  }
  if (h.time) {
    out += "(time ";
    detail::append_g(out, *h.time);
    out.push_back(')');
  }
  // NOTE: monitor message 4 of the recording has (time 0)(team_left Probe)(half 1): names follow time.
  for (const auto* name : {&h.team_left, &h.team_right}) {
    if (!*name) continue;
    detail::require_atom_text(**name, "team name");
    out += name == &h.team_left ? "(team_left " : "(team_right ";
    out += **name;
    out.push_back(')');
  }
  const std::pair<const char*, const std::optional<int>*> ints[] = {
      {"half", &h.half}, {"score_left", &h.score_left}, {"score_right", &h.score_right}, {"play_mode", &h.play_mode}};
  for (const auto& [name, value] : ints) {
    if (!*value) continue;
    out.push_back('(');
    out += name;
    out.push_back(' ');
    detail::append_int(out, **value);
    out.push_back(')');
  }
  for (const auto& u : h.unknown) print_sexp(u, out);
  out.push_back(')');
}

}  // namespace

Result<MonitorMessage> parse_monitor_message(std::string_view text, const SexpLimits& limits) {
  SexpTree tree;
  if (auto e = parse_sexp_into(text, tree, limits)) return std::move(*e);
  MonitorMessage m;
  auto roots = tree.roots();
  auto it = roots.begin();
  if (it == roots.end()) return Error{0, "header", "empty monitor message"};
  if (auto e = parse_header(*it, m.header)) return std::move(*e);
  ++it;
  if (it == roots.end()) return m;

  // (RSG 0 1) or (RDS 0 1), then the list of top-level nodes
  SexpNode kind = *it;
  std::string_view k = kind.head();
  if ((k != "RSG" && k != "RDS") || kind.size() != 3) {
    return error_at(kind, "scene", "expected (RSG MAJOR MINOR) or (RDS MAJOR MINOR)");
  }
  SceneGraph g;
  g.full = k == "RSG";
  auto major = kind[1].to_int("scene.version");
  if (!major) return major.error();
  auto minor = kind[2].to_int("scene.version");
  if (!minor) return minor.error();
  g.version_major = major.value();
  g.version_minor = minor.value();
  ++it;
  if (it == roots.end()) return error_at(kind, "scene", "the node list is missing");
  SexpNode list = *it;
  std::size_t i = 0;
  for (SexpNode nd : list) {
    auto node = detail::parse_scene_node(nd, std::to_string(i++));
    if (!node) return node.error();
    g.nodes.push_back(std::move(node).value());
  }
  if (++it != roots.end()) return error_at(*it, "scene", "unexpected item after the node list");
  m.scene = std::move(g);
  return m;
}

std::string format_monitor_message(const MonitorMessage& message) {
  std::string out;
  append_header(out, message.header);
  if (message.scene) {
    const SceneGraph& g = *message.scene;
    out += g.full ? "(RSG " : "(RDS ";
    detail::append_int(out, g.version_major);
    out.push_back(' ');
    detail::append_int(out, g.version_minor);
    out += ")(";
    for (const auto& n : g.nodes) detail::append_scene_node(out, n);
    out.push_back(')');
  }
  return out;
}

}  // namespace gs::proto
