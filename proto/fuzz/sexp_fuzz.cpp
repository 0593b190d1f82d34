// libFuzzer target: every proto parser on arbitrary bytes. Besides the sanitizers' checks it
// asserts the invariants the tests rely on: a tree that parses prints and re-parses to itself,
// and what a typed formatter writes from a parsed value parses again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "proto/agent_messages.hpp"
#include "proto/cluster_messages.hpp"
#include "proto/monitor_messages.hpp"
#include "proto/sexp.hpp"

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

// NOTE: a wire angle within an ulp of DBL_MAX degrees can overflow to inf on its way back from
// radians; such text is allowed not to parse again.
bool finite_text(std::string_view s) {
  return s.find("inf") == std::string_view::npos && s.find("nan") == std::string_view::npos;
}

// what a formatter wrote from a parsed value parses again
template <class Parse>
void require_reparses(const std::string& formatted, Parse parse) {
  if (finite_text(formatted)) require(parse(formatted).ok());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  using namespace gs::proto;

  // raw trees: print(parse(x)) parses back to the same tree
  auto tree = parse_sexp(text);
  if (tree.ok()) {
    auto again = parse_sexp(print_sexp(tree.value()));
    require(again.ok() && again.value() == tree.value());
  }

  // typed agent messages: what we format from a parsed value is valid again
  auto p = parse_perception(text);
  if (p.ok()) require_reparses(format_perception(p.value()), [](const std::string& s) { return parse_perception(s); });
  auto c = parse_commands(text);
  if (c.ok()) require_reparses(format_commands(c.value()), [](const std::string& s) { return parse_commands(s); });

  // monitor messages, both directions
  auto t = parse_trainer_commands(text);
  if (t.ok()) {
    require_reparses(format_trainer_commands(t.value()), [](const std::string& s) { return parse_trainer_commands(s); });
  }
  auto m = parse_monitor_message(text);
  if (m.ok()) {
    require_reparses(format_monitor_message(m.value()), [](const std::string& s) { return parse_monitor_message(s); });
    if (m.value().scene) {
      static_cast<void>(mesh_poses(*m.value().scene));
      SceneGraph copy = *m.value().scene;
      require(!apply_scene_update(copy, *m.value().scene).has_value());
    }
  }

  // cluster JSON: a valid message writes and reads back to itself
  auto j = parse_cluster_message(text);
  if (j.ok()) {
    auto back = parse_cluster_message(to_json(j.value()));
    require(back.ok() && back.value() == j.value());
  }
  return 0;
}
