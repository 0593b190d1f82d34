// Parsing of proto/agent_messages.hpp's Perception; formatting is in perception_format.cpp and
// the effector commands in agent_commands.cpp.
#include "proto/agent_messages.hpp"

#include "proto/detail/fields.hpp"
#include "proto/units.hpp"

namespace gs::proto {

using detail::error_at;
using detail::read_atom;
using detail::read_integer;
using detail::read_number;
using detail::read_vec3;

const HingeJointState* Perception::joint(std::string_view name) const {
  for (const auto& j : joints) {
    if (j.name == name) return &j;
  }
  return nullptr;
}

const ForceResistance* Perception::frp(std::string_view name) const {
  for (const auto& f : frps) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

namespace {

// Propagates an error out of the enclosing function returning std::optional<Error>.
#define GS_TRY_ASSIGN(target, expr) \
  do {                              \
    auto gs_r_ = (expr);            \
    if (!gs_r_) return gs_r_.error(); \
    target = gs_r_.value();         \
  } while (false)

Vec3 vec3_deg_to_rad(const Vec3& v) { return {deg_to_rad(v[0]), deg_to_rad(v[1]), deg_to_rad(v[2])}; }

std::optional<Error> missing(SexpNode node, std::string_view field) {
  return error_at(node, field, "missing");
}

// (time (now T))
std::optional<Error> parse_time(SexpNode root, Perception& out) {
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    if ((*it).head() == "now") {
      double t = 0.0;
      GS_TRY_ASSIGN(t, read_number(*it, "time.now"));
      out.time = t;
      return std::nullopt;
    }
  }
  return missing(root, "time.now");
}

std::optional<Error> parse_game_state(SexpNode root, Perception& out) {
  GameState gs;
  bool have_pm = false;
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    SexpNode item = *it;
    std::string_view h = item.head();
    int n = 0;
    if (h == "unum") {
      GS_TRY_ASSIGN(n, read_integer(item, "GS.unum"));
      gs.unum = n;
    } else if (h == "team") {
      std::string_view side;
      GS_TRY_ASSIGN(side, read_atom(item, "GS.team"));
      if (side == "left") {
        gs.team = Side::left;
      } else if (side == "right") {
        gs.team = Side::right;
      } else {
        return error_at(item, "GS.team", "expected left or right, got '" + std::string(side) + "'");
      }
    } else if (h == "sl") {
      GS_TRY_ASSIGN(n, read_integer(item, "GS.sl"));
      gs.score_left = n;
    } else if (h == "sr") {
      GS_TRY_ASSIGN(n, read_integer(item, "GS.sr"));
      gs.score_right = n;
    } else if (h == "t") {
      GS_TRY_ASSIGN(gs.game_time, read_number(item, "GS.t"));
    } else if (h == "pm") {
      std::string_view pm;
      GS_TRY_ASSIGN(pm, read_atom(item, "GS.pm"));
      gs.play_mode.assign(pm);
      have_pm = true;
    }
  }
  if (!have_pm) return missing(root, "GS.pm");
  out.game = std::move(gs);
  return std::nullopt;
}

// (GYR (n torso) (rt X Y Z)) and (ACC (n torso) (a X Y Z)): a name and one vector
std::optional<Error> parse_named_vec3(SexpNode root, std::string_view vec_key, std::string_view name_field,
                                      std::string_view vec_field, std::string& name, Vec3& v) {
  bool have_name = false;
  bool have_vec = false;
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    std::string_view h = (*it).head();
    if (h == "n") {
      std::string_view n;
      GS_TRY_ASSIGN(n, read_atom(*it, name_field));
      name.assign(n);
      have_name = true;
    } else if (h == vec_key) {
      GS_TRY_ASSIGN(v, read_vec3(*it, vec_field));
      have_vec = true;
    }
  }
  if (!have_name) return missing(root, name_field);
  if (!have_vec) return missing(root, vec_field);
  return std::nullopt;
}

std::optional<Error> parse_hinge(SexpNode root, HingeJointState& j) {
  bool have_name = false;
  bool have_angle = false;
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    std::string_view h = (*it).head();
    if (h == "n") {
      std::string_view n;
      GS_TRY_ASSIGN(n, read_atom(*it, "HJ.n"));
      j.name.assign(n);
      have_name = true;
    } else if (h == "ax") {
      double deg = 0.0;
      GS_TRY_ASSIGN(deg, read_number(*it, "HJ.ax"));
      j.angle = deg_to_rad(deg);
      have_angle = true;
    }
  }
  if (!have_name) return missing(root, "HJ.n");
  if (!have_angle) return missing(root, "HJ.ax");
  return std::nullopt;
}

std::optional<Error> parse_frp(SexpNode root, ForceResistance& f) {
  bool have[3] = {false, false, false};
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    std::string_view h = (*it).head();
    if (h == "n") {
      std::string_view n;
      GS_TRY_ASSIGN(n, read_atom(*it, "FRP.n"));
      f.name.assign(n);
      have[0] = true;
    } else if (h == "c") {
      GS_TRY_ASSIGN(f.centre, read_vec3(*it, "FRP.c"));
      have[1] = true;
    } else if (h == "f") {
      GS_TRY_ASSIGN(f.force, read_vec3(*it, "FRP.f"));
      have[2] = true;
    }
  }
  if (!have[0]) return missing(root, "FRP.n");
  if (!have[1]) return missing(root, "FRP.c");
  if (!have[2]) return missing(root, "FRP.f");
  return std::nullopt;
}

// Parses one item into a new element at the back of `items`; an unusable item is taken out
// again, so that only whole items are kept.
template <class T, class Parse>
std::optional<Error> parse_back(std::vector<T>& items, Parse parse) {
  auto e = parse(items.emplace_back());
  if (e) items.pop_back();
  return e;
}

// Sets `target` to the value read, or leaves it as it was and returns the Error.
template <class T>
std::optional<Error> read_into(std::optional<T>& target, Result<T> r) {
  if (!r) return r.error();
  target = r.value();
  return std::nullopt;
}

// Keeps the Error of a dropped item in `skipped` (nothing when `e` is empty).
// NOTE: taken straight from the parser's return, not assigned to an optional first: an
// optional<Error> assignment is a call of its own, and there are some 50 items per message.
void note(std::vector<Error>& skipped, std::optional<Error> e) {
  if (e) [[unlikely]] skipped.push_back(std::move(*e));
}

// (pol DIST THETA PHI), degrees on the wire
Result<Polar> parse_polar(SexpNode pol, std::string_view field) {
  if (pol.head() != "pol") return error_at(pol, field, "expected (pol DIST THETA PHI)");
  auto v = read_vec3(pol, field);
  if (!v) return v.error();
  const Vec3& d = v.value();
  return Polar{d[0], deg_to_rad(d[1]), deg_to_rad(d[2])};
}

// (NAME (pol ...)): a flag, goal post, ball or body part
bool is_seen_object(SexpNode item) { return item.size() == 2 && item[1].head() == "pol"; }

std::optional<Error> parse_object(std::string_view name, SexpNode pol, std::string_view field, SeenObject& o) {
  o.name.assign(name);
  GS_TRY_ASSIGN(o.pol, parse_polar(pol, field));
  return std::nullopt;
}

// (L (pol ...) (pol ...))
std::optional<Error> parse_line(SexpNode item, SeenLine& line) {
  if (item.size() != 3) return error_at(item, "See.L", "expected two (pol ...) points");
  GS_TRY_ASSIGN(line.begin, parse_polar(item[1], "See.L.pol"));
  GS_TRY_ASSIGN(line.end, parse_polar(item[2], "See.L.pol"));
  return std::nullopt;
}

// (P (team T) (id N) (PART (pol ...))...): an unusable part is dropped and noted in `skipped`;
// an unusable team or id is the player's own Error (it drops the whole player)
std::optional<Error> parse_player(SexpNode item, SeenPlayer& p, std::vector<Error>& skipped) {
  for (auto it = ++item.begin(); it != item.end(); ++it) {
    SexpNode part = *it;
    std::string_view h = part.head();
    if (h == "team") {
      std::string_view team;
      GS_TRY_ASSIGN(team, read_atom(part, "See.P.team"));
      p.team.assign(team);
    } else if (h == "id") {
      int id = 0;
      GS_TRY_ASSIGN(id, read_integer(part, "See.P.id"));
      p.id = id;
    } else if (!h.empty() && is_seen_object(part)) {
      note(skipped, parse_back(p.parts, [&](SeenObject& o) { return parse_object(h, part[1], "See.P.pol", o); }));
    } else {
      note(skipped, error_at(part, "See.P", "expected (team T), (id N) or (PART (pol ...))"));
    }
  }
  return std::nullopt;
}

// Reads a whole See; each unusable item (or player part) is dropped and noted in `skipped`.
void parse_see(SexpNode root, Vision& v, std::vector<Error>& skipped) {
  for (auto it = ++root.begin(); it != root.end(); ++it) {
    SexpNode item = *it;
    std::string_view h = item.head();
    if (h == "P") {
      // a dropped player takes the notes of its parts with it: one note per dropped object
      const std::size_t mark = skipped.size();
      if (auto e = parse_back(v.players, [&](SeenPlayer& p) { return parse_player(item, p, skipped); })) {
        skipped.erase(skipped.begin() + static_cast<std::ptrdiff_t>(mark), skipped.end());
        note(skipped, std::move(e));
      }
    } else if (h == "L") {
      note(skipped, parse_back(v.lines, [&](SeenLine& line) { return parse_line(item, line); }));
    } else if (h == "mypos") {
      note(skipped, read_into(v.mypos, read_vec3(item, "See.mypos")));
    } else if (h == "myorien") {
      auto deg = read_number(item, "See.myorien");
      if (deg) {
        v.myorien = deg_to_rad(deg.value());
      } else {
        note(skipped, deg.error());
      }
    } else if (h == "ballpos") {
      note(skipped, read_into(v.ballpos, read_vec3(item, "See.ballpos")));
    } else if (!h.empty() && is_seen_object(item)) {
      note(skipped, parse_back(v.objects, [&](SeenObject& o) { return parse_object(h, item[1], "See.pol", o); }));
    } else if (item.is_list()) {
      v.unknown.push_back(SexpTree::copy_of(item));
    } else {
      note(skipped, error_at(item, "See", "expected a list, got the atom '" + std::string(item.text()) + "'"));
    }
  }
}

// (hear TIME self|DIR MESSAGE), or with the team name first: (hear TEAM TIME self|DIR MESSAGE)
std::optional<Error> parse_hear(SexpNode root, Hear& h) {
  const std::size_t n = root.size();
  if (n != 4 && n != 5) return error_at(root, "hear", "expected (hear [TEAM] TIME self|DIRECTION MESSAGE)");
  std::size_t i = 1;
  if (n == 5) {
    if (!root[1].is_atom()) return error_at(root[1], "hear.team", "expected a name, got a list");
    h.team = std::string(root[1].text());
    i = 2;
  }
  GS_TRY_ASSIGN(h.time, root[i].to_double("hear.time"));
  SexpNode dir = root[i + 1];
  if (dir.is_atom() && dir.text() == "self") {
    h.self = true;
  } else {
    double deg = 0.0;
    GS_TRY_ASSIGN(deg, dir.to_double("hear.direction"));
    h.direction = deg_to_rad(deg);
  }
  SexpNode msg = root[i + 2];
  if (!msg.is_atom()) return error_at(msg, "hear.message", "expected an atom, got a list");
  h.message.assign(msg.text());
  return std::nullopt;
}

// (GYR (n NAME) (rt X Y Z)), deg/s on the wire
std::optional<Error> parse_gyro(SexpNode root, GyroRate& g) {
  if (auto e = parse_named_vec3(root, "rt", "GYR.n", "GYR.rt", g.name, g.rate)) return e;
  g.rate = vec3_deg_to_rad(g.rate);
  return std::nullopt;
}

void clear_keep_memory(Perception& p) {
  p.time.reset();
  p.game.reset();
  p.hears.clear();
  p.gyros.clear();
  p.accels.clear();
  p.joints.clear();
  p.frps.clear();
  if (p.vision) {
    p.vision->objects.clear();
    p.vision->players.clear();
    p.vision->lines.clear();
    p.vision->unknown.clear();
    p.vision->mypos.reset();
    p.vision->myorien.reset();
    p.vision->ballpos.reset();
  }
  p.unknown.clear();
  p.skipped.clear();
}

}  // namespace

std::optional<Error> parse_perception_into(std::string_view text, Perception& out, SexpTree& scratch,
                                           const SexpLimits& limits) {
  if (auto e = parse_sexp_into(text, scratch, limits)) return e;
  clear_keep_memory(out);
  bool saw_see = false;
  for (SexpNode root : scratch.roots()) {
    std::string_view h = root.head();
    // each perceptor item is kept whole or dropped with its Error noted in out.skipped
    if (h == "HJ") {
      note(out.skipped, parse_back(out.joints, [&](HingeJointState& j) { return parse_hinge(root, j); }));
    } else if (h == "time") {
      note(out.skipped, parse_time(root, out));
    } else if (h == "GS") {
      note(out.skipped, parse_game_state(root, out));
    } else if (h == "GYR") {
      note(out.skipped, parse_back(out.gyros, [&](GyroRate& g) { return parse_gyro(root, g); }));
    } else if (h == "ACC") {
      note(out.skipped, parse_back(out.accels, [&](Accelerometer& a) {
             return parse_named_vec3(root, "a", "ACC.n", "ACC.a", a.name, a.accel);
           }));
    } else if (h == "FRP") {
      note(out.skipped, parse_back(out.frps, [&](ForceResistance& f) { return parse_frp(root, f); }));
    } else if (h == "See") {
      // reuse the vectors of the previous vision, if any; a second See adds to the first
      saw_see = true;
      if (!out.vision) out.vision.emplace();
      parse_see(root, *out.vision, out.skipped);
    } else if (h == "hear") {
      note(out.skipped, parse_back(out.hears, [&](Hear& hear) { return parse_hear(root, hear); }));
    } else {
      out.unknown.push_back(SexpTree::copy_of(root));
    }
  }
  if (!saw_see) out.vision.reset();
  return std::nullopt;
}

Result<Perception> parse_perception(std::string_view text, const SexpLimits& limits) {
  Perception p;
  SexpTree scratch;
  if (auto e = parse_perception_into(text, p, scratch, limits)) return std::move(*e);
  return p;
}

}  // namespace gs::proto
