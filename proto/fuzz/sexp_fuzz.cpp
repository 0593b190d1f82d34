// libFuzzer target: every proto parser on arbitrary bytes. Besides the sanitizers' checks it
// asserts the invariants the tests rely on: a tree that parses prints and re-parses to itself,
// what a typed formatter writes from a parsed value parses again, and for a perception, to the
// same value up to the %.2f of the wire.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "proto/agent_messages.hpp"
#include "proto/cluster_messages.hpp"
#include "proto/monitor_messages.hpp"
#include "proto/sexp.hpp"
#include "proto/units.hpp"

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

// ---- a perception against its formatted and re-parsed copy ------------------------------------

// `a` written as %.2f in wire units (`unit` SI units each: pi/180 for degrees) and read back as
// `b`: within half a hundredth, plus the conversions' rounding
bool near(double a, double b, double unit = 1.0) {
  return std::abs(a - b) <= 0.005 * unit * (1 + 1e-9) + 1e-12 * std::max({1.0, std::abs(a), std::abs(b)});
}
constexpr double kDeg = gs::proto::deg_to_rad(1.0);

bool near3(const gs::proto::Vec3& a, const gs::proto::Vec3& b, double unit = 1.0) {
  return near(a[0], b[0], unit) && near(a[1], b[1], unit) && near(a[2], b[2], unit);
}
bool near_polar(const gs::proto::Polar& a, const gs::proto::Polar& b) {
  return near(a.distance, b.distance) && near(a.theta, b.theta, kDeg) && near(a.phi, b.phi, kDeg);
}
template <class T>
bool near_opt(const std::optional<T>& a, const std::optional<T>& b, double unit = 1.0) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  if constexpr (std::is_same_v<T, double>) {
    return near(*a, *b, unit);
  } else {
    return near3(*a, *b, unit);
  }
}
template <class T, class Same>
bool all_same(const std::vector<T>& a, const std::vector<T>& b, Same same) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same(a[i], b[i])) return false;
  }
  return true;
}
bool near_object(const gs::proto::SeenObject& a, const gs::proto::SeenObject& b) {
  return a.name == b.name && near_polar(a.pol, b.pol);
}

// Every item `a` kept is in `b` with the same names and texts and numbers within the wire's
// rounding. NOTE: the FRPs are compared in name order: the formatter puts each before its foot's
// ankle joint, which may reorder FRPs of different feet (the same foot's keep their order).
bool same_kept(const gs::proto::Perception& a, const gs::proto::Perception& b) {
  using namespace gs::proto;
  if (!near_opt(a.time, b.time)) return false;
  if (a.game.has_value() != b.game.has_value()) return false;
  if (a.game) {
    const GameState& x = *a.game;
    const GameState& y = *b.game;
    if (x.unum != y.unum || x.team != y.team || x.score_left != y.score_left || x.score_right != y.score_right ||
        x.play_mode != y.play_mode || !near(x.game_time, y.game_time)) {
      return false;
    }
  }
  const bool inertial =
      all_same(a.hears, b.hears,
               [](const Hear& x, const Hear& y) {
                 return x.team == y.team && x.self == y.self && x.message == y.message && near(x.time, y.time) &&
                        near(x.direction, y.direction, kDeg);
               }) &&
      all_same(a.gyros, b.gyros,
               [](const GyroRate& x, const GyroRate& y) { return x.name == y.name && near3(x.rate, y.rate, kDeg); }) &&
      all_same(a.accels, b.accels,
               [](const Accelerometer& x, const Accelerometer& y) { return x.name == y.name && near3(x.accel, y.accel); }) &&
      all_same(a.joints, b.joints, [](const HingeJointState& x, const HingeJointState& y) {
        return x.name == y.name && near(x.angle, y.angle, kDeg);
      });
  if (!inertial) return false;
  auto by_name = [](std::vector<ForceResistance> v) {
    std::stable_sort(v.begin(), v.end(), [](const auto& x, const auto& y) { return x.name < y.name; });
    return v;
  };
  if (!all_same(by_name(a.frps), by_name(b.frps), [](const ForceResistance& x, const ForceResistance& y) {
        return x.name == y.name && near3(x.centre, y.centre) && near3(x.force, y.force);
      })) {
    return false;
  }
  if (a.vision.has_value() != b.vision.has_value()) return false;
  if (a.vision) {
    const Vision& x = *a.vision;
    const Vision& y = *b.vision;
    const bool seen =
        all_same(x.objects, y.objects, near_object) &&
        all_same(x.players, y.players,
                 [](const SeenPlayer& p, const SeenPlayer& q) {
                   return p.team == q.team && p.id == q.id && all_same(p.parts, q.parts, near_object);
                 }) &&
        near_opt(x.mypos, y.mypos) && near_opt(x.myorien, y.myorien, kDeg) && near_opt(x.ballpos, y.ballpos) &&
        all_same(x.lines, y.lines,
                 [](const SeenLine& l, const SeenLine& m) {
                   return near_polar(l.begin, m.begin) && near_polar(l.end, m.end);
                 }) &&
        x.unknown == y.unknown;
    if (!seen) return false;
  }
  return a.unknown == b.unknown;
}

// The text a perception formats to parses again, always (only syntax is an error), and back to
// every item that was kept; a value whose wire form overflows (an angle within an ulp of
// DBL_MAX degrees comes back from radians as inf) may be the one thing dropped.
void require_perception_reparses(const gs::proto::Perception& p) {
  using namespace gs::proto;
  const std::string text = format_perception(p);
  const SexpLimits limits{SexpLimits{}.max_depth, std::max(SexpLimits{}.max_bytes, text.size())};
  auto back = parse_perception(text, limits);
  require(back.ok());
  const Perception& q = back.value();
  if (q.skipped.empty()) {
    require(same_kept(p, q));
    return;
  }
  for (const Error& e : q.skipped) {
    const std::string_view at = std::string_view(text).substr(e.offset);
    require(at.starts_with("inf") || at.starts_with("-inf"));
  }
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
  if (p.ok()) require_perception_reparses(p.value());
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
