// The agent -> server half of proto/agent_messages.hpp: effector commands.
#include "proto/agent_messages.hpp"

#include <string>

#include "proto/detail/fields.hpp"
#include "proto/units.hpp"

namespace gs::proto {

using detail::error_at;

namespace {

// he1, lae3, rle7: letters, then 'e', then digits
bool is_hinge_name(std::string_view name) {
  const auto e = name.rfind('e');
  if (e == std::string_view::npos || e == 0 || e + 1 == name.size()) return false;
  for (std::size_t i = 0; i < e; ++i) {
    if (name[i] < 'a' || name[i] > 'z') return false;
  }
  for (std::size_t i = e + 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return false;
  }
  return true;
}

Result<Command> parse_scene(SexpNode root) {
  const std::size_t n = root.size();
  if (n != 2 && n != 3) return error_at(root, "scene", "expected (scene PATH [ROBOT_TYPE])");
  if (!root[1].is_atom()) return error_at(root[1], "scene.path", "expected a path, got a list");
  SceneCommand c{std::string(root[1].text()), std::nullopt};
  if (n == 3) {
    auto t = root[2].to_int("scene.robot_type");
    if (!t) return t.error();
    c.robot_type = t.value();
  }
  return Command{std::move(c)};
}

Result<Command> parse_init(SexpNode root) {
  InitCommand c;
  bool have_team = false;
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    std::string_view h = (*it).head();
    if (h == "unum") {
      auto u = detail::read_integer(*it, "init.unum");
      if (!u) return u.error();
      c.unum = u.value();
    } else if (h == "teamname") {
      auto t = detail::read_atom(*it, "init.teamname");
      if (!t) return t.error();
      c.team_name.assign(t.value());
      have_team = true;
    } else {
      return error_at(*it, "init", "expected (unum N) or (teamname NAME)");
    }
  }
  if (!have_team) return error_at(root, "init.teamname", "missing");
  return Command{std::move(c)};
}

Result<Command> parse_beam(SexpNode root) {
  if (root.size() != 4) return error_at(root, "beam", "expected (beam X Y ANGLE)");
  double v[3] = {0.0, 0.0, 0.0};
  const char* fields[3] = {"beam.x", "beam.y", "beam.angle"};
  auto it = root.begin();
  for (int i = 0; i < 3; ++i) {
    ++it;
    auto x = (*it).to_double(fields[i]);
    if (!x) return x.error();
    v[i] = x.value();
  }
  return Command{BeamCommand{v[0], v[1], deg_to_rad(v[2])}};
}

Result<Command> parse_command(SexpNode root) {
  std::string_view h = root.head();
  if (h == "syn" && root.size() == 1) return Command{SynCommand{}};
  if (h == "pass" && root.size() == 1) return Command{PassCommand{}};
  if (h == "scene") return parse_scene(root);
  if (h == "init") return parse_init(root);
  if (h == "beam") return parse_beam(root);
  if (h == "say") {
    if (root.size() != 2 || !root[1].is_atom()) return error_at(root, "say.message", "expected (say MESSAGE)");
    return Command{SayCommand{std::string(root[1].text())}};
  }
  if (is_hinge_name(h) && root.size() == 2) {
    auto v = root[1].to_double(h);
    if (!v) return v.error();
    return Command{HingeCommand{std::string(h), v.value()}};
  }
  return Command{UnknownCommand{SexpTree::copy_of(root)}};
}

}  // namespace

Result<std::vector<Command>> parse_commands(std::string_view text, const SexpLimits& limits) {
  SexpTree tree;
  if (auto e = parse_sexp_into(text, tree, limits)) return std::move(*e);
  std::vector<Command> out;
  for (SexpNode root : tree.roots()) {
    auto c = parse_command(root);
    if (!c) return c.error();
    out.push_back(std::move(c).value());
  }
  return out;
}

void format_command(const Command& command, std::string& out) {
  struct Writer {
    std::string& out;
    void operator()(const SceneCommand& c) const {
      detail::require_atom_text(c.rsg_path, "scene path");
      out += "(scene ";
      out += c.rsg_path;
      if (c.robot_type) {
        out.push_back(' ');
        detail::append_int(out, *c.robot_type);
      }
      out.push_back(')');
    }
    void operator()(const InitCommand& c) const {
      detail::require_atom_text(c.team_name, "team name");
      out += "(init (unum ";
      detail::append_int(out, c.unum);
      out += ")(teamname ";
      out += c.team_name;
      out += "))";
    }
    void operator()(const BeamCommand& c) const {
      out += "(beam ";
      detail::append_decimal6(out, c.x);
      out.push_back(' ');
      detail::append_decimal6(out, c.y);
      out.push_back(' ');
      detail::append_decimal6(out, rad_to_deg(c.angle));
      out.push_back(')');
    }
    void operator()(const HingeCommand& c) const {
      detail::require_atom_text(c.name, "effector name");
      out.push_back('(');
      out += c.name;
      out.push_back(' ');
      detail::append_shortest(out, c.velocity);
      out.push_back(')');
    }
    void operator()(const SynCommand&) const { out += "(syn)"; }
    void operator()(const SayCommand& c) const {
      detail::require_atom_text(c.message, "say message");
      out += "(say ";
      out += c.message;
      out.push_back(')');
    }
    void operator()(const PassCommand&) const { out += "(pass)"; }
    void operator()(const UnknownCommand& c) const { print_sexp(c.tree, out); }
  };
  std::visit(Writer{out}, command);
}

std::string format_commands(const std::vector<Command>& commands) {
  std::string out;
  out.reserve(commands.size() * 12);
  for (const auto& c : commands) format_command(c, out);
  return out;
}

}  // namespace gs::proto
