// The scene-graph half of proto/monitor_messages.hpp: (nd ...) nodes, their transforms, and the
// poses a trainer reads from them.
#include "proto/monitor_messages.hpp"

#include <string>

#include "proto/detail/fields.hpp"

namespace gs::proto {

using detail::error_at;

std::string_view SceneNode::mesh() const {
  for (const auto& p : props) {
    if (p.name == "load" && !p.args.empty()) return p.args.front();
  }
  return {};
}

namespace detail {

// (nd [KIND] [(SLT m00 ... m33)] (PROP ARGS...)... (nd ...)...); `path` names the node in errors
Result<SceneNode> parse_scene_node(SexpNode nd, std::string_view path) {
  const std::string field = "scene.nd[" + std::string(path) + "]";
  if (nd.head() != "nd") return error_at(nd, field, "expected (nd ...)");
  SceneNode node;
  std::size_t child = 0;
  bool first = true;
  for (auto it = ++nd.begin(); it != nd.end(); ++it, first = false) {
    SexpNode item = *it;
    if (item.is_atom()) {
      if (!first) return error_at(item, field, "a node's kind must come first");
      node.kind.assign(item.text());
      continue;
    }
    std::string_view h = item.head();
    if (h == "nd") {
      auto c = parse_scene_node(item, std::string(path) + "." + std::to_string(child++));
      if (!c) return c.error();
      node.children.push_back(std::move(c).value());
    } else if (h == "SLT") {
      if (item.size() != 17) return error_at(item, field + ".SLT", "expected 16 numbers");
      Transform m{};
      auto v = item.begin();
      for (std::size_t i = 0; i < 16; ++i) {
        ++v;
        auto x = (*v).to_double(field + ".SLT");
        if (!x) return x.error();
        m[i] = x.value();
      }
      node.transform = m;
    } else if (!h.empty()) {
      auto& p = node.props.emplace_back();
      p.name.assign(h);
      for (auto a = ++item.begin(); a != item.end(); ++a) {
        if (!(*a).is_atom()) return error_at(*a, field + "." + std::string(h), "expected atoms, got a list");
        p.args.emplace_back((*a).text());
      }
    } else {
      return error_at(item, field, "expected (nd ...), (SLT ...) or (PROPERTY ...)");
    }
  }
  return node;
}

void append_scene_node(std::string& out, const SceneNode& node) {
  out += "(nd";
  if (!node.kind.empty()) {
    require_atom_text(node.kind, "scene node kind");
    out.push_back(' ');
    out += node.kind;
  }
  if (node.transform) {
    out += " (SLT";
    for (double v : *node.transform) {
      out.push_back(' ');
      append_g(out, v);
    }
    out.push_back(')');
  }
  // NOTE: rcssserver3d writes a space before each property but none before resetMaterials.
  for (const auto& p : node.props) {
    require_atom_text(p.name, "scene property");
    if (p.name != "resetMaterials") out.push_back(' ');
    out.push_back('(');
    out += p.name;
    for (const auto& a : p.args) {
      require_atom_text(a, "scene property argument");
      out.push_back(' ');
      out += a;
    }
    out.push_back(')');
  }
  for (const auto& c : node.children) append_scene_node(out, c);
  out.push_back(')');
}

}  // namespace detail

Transform multiply(const Transform& a, const Transform& b) {
  Transform r{};
  for (int c = 0; c < 4; ++c) {
    for (int row = 0; row < 4; ++row) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += a[static_cast<std::size_t>(4 * k + row)] * b[static_cast<std::size_t>(4 * c + k)];
      r[static_cast<std::size_t>(4 * c + row)] = s;
    }
  }
  return r;
}

namespace {

constexpr Transform kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

void collect_poses(const SceneNode& node, const Transform& parent, std::vector<MeshPose>& out) {
  const Transform world = node.transform ? multiply(parent, *node.transform) : parent;
  if (std::string_view m = node.mesh(); !m.empty()) out.push_back({std::string(m), world});
  for (const auto& c : node.children) collect_poses(c, world, out);
}

std::optional<Error> apply_node(SceneNode& node, const SceneNode& update, const std::string& path) {
  if (node.children.size() != update.children.size()) {
    return Error{0, "scene.nd[" + path + "]",
                 "update has " + std::to_string(update.children.size()) + " children where the graph has " +
                     std::to_string(node.children.size())};
  }
  if (update.transform) node.transform = update.transform;
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    if (auto e = apply_node(node.children[i], update.children[i], path + "." + std::to_string(i))) return e;
  }
  return std::nullopt;
}

}  // namespace

std::vector<MeshPose> mesh_poses(const SceneGraph& graph) {
  std::vector<MeshPose> out;
  for (const auto& n : graph.nodes) collect_poses(n, kIdentity, out);
  return out;
}

std::optional<Error> apply_scene_update(SceneGraph& graph, const SceneGraph& update) {
  if (graph.nodes.size() != update.nodes.size()) {
    return Error{0, "scene",
                 "update has " + std::to_string(update.nodes.size()) + " top-level nodes where the graph has " +
                     std::to_string(graph.nodes.size())};
  }
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    if (auto e = apply_node(graph.nodes[i], update.nodes[i], std::to_string(i))) return e;
  }
  return std::nullopt;
}

}  // namespace gs::proto
