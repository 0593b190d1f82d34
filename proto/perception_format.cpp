// Formatting of proto/agent_messages.hpp's Perception, byte for byte as rcssserver3d writes it.
#include "proto/agent_messages.hpp"

#include "proto/detail/wire.hpp"
#include "proto/units.hpp"

namespace gs::proto {

using detail::append_fixed2;

namespace {

void append_vec3_fixed2(std::string& out, const Vec3& v) {
  append_fixed2(out, v[0]);
  out.push_back(' ');
  append_fixed2(out, v[1]);
  out.push_back(' ');
  append_fixed2(out, v[2]);
}

void append_polar(std::string& out, const Polar& p) {
  out += "(pol ";
  append_fixed2(out, p.distance);
  out.push_back(' ');
  append_fixed2(out, rad_to_deg(p.theta));
  out.push_back(' ');
  append_fixed2(out, rad_to_deg(p.phi));
  out.push_back(')');
}

void append_object(std::string& out, const SeenObject& o) {
  out.push_back('(');
  out += o.name;
  out.push_back(' ');
  append_polar(out, o.pol);
  out.push_back(')');
}

void append_see(std::string& out, const Vision& v) {
  out += "(See";
  for (const auto& o : v.objects) {
    out.push_back(' ');
    append_object(out, o);
  }
  for (const auto& p : v.players) {
    out += " (P (team ";
    out += p.team;
    out.push_back(')');
    if (p.id) {
      out += " (id ";
      detail::append_int(out, *p.id);
      out.push_back(')');
    }
    for (const auto& part : p.parts) {
      out.push_back(' ');
      append_object(out, part);
    }
    out.push_back(')');
  }
  if (v.mypos) {
    out += " (mypos ";
    append_vec3_fixed2(out, *v.mypos);
    out.push_back(')');
  }
  if (v.myorien) {
    out += " (myorien ";
    append_fixed2(out, rad_to_deg(*v.myorien));
    out.push_back(')');
  }
  if (v.ballpos) {
    out += " (ballpos ";
    append_vec3_fixed2(out, *v.ballpos);
    out.push_back(')');
  }
  for (const auto& l : v.lines) {
    out += " (L ";
    append_polar(out, l.begin);
    out.push_back(' ');
    append_polar(out, l.end);
    out.push_back(')');
  }
  for (const auto& u : v.unknown) {
    out.push_back(' ');
    print_sexp(u, out);
  }
  out.push_back(')');
}

void append_frp(std::string& out, const ForceResistance& f) {
  out += "(FRP (n ";
  out += f.name;
  out += ") (c ";
  append_vec3_fixed2(out, f.centre);
  out += ") (f ";
  append_vec3_fixed2(out, f.force);
  out += "))";
}

// NOTE: the server writes perceptors in its scene-graph order: a foot's FRP sits just before the
// joint below it (the ankle roll, or the toe joint for the toe FRP of type 4); See follows the
// neck's hj2 because the camera is in the head.
std::string_view frp_anchor_joint(std::string_view frp) {
  if (frp == "lf") return "llj6";
  if (frp == "rf") return "rlj6";
  if (frp == "lf1") return "llj7";
  if (frp == "rf1") return "rlj7";
  return {};
}

}  // namespace

void format_perception(const Perception& p, std::string& out) {
  // time and game state
  if (p.time) {
    out += "(time (now ";
    append_fixed2(out, *p.time);
    out += "))";
  }
  if (p.game) {
    const GameState& g = *p.game;
    out += "(GS ";
    if (g.unum) {
      out += "(unum ";
      detail::append_int(out, *g.unum);
      out += ") ";
    }
    if (g.team) out += *g.team == Side::left ? "(team left) " : "(team right) ";
    out += "(sl ";
    detail::append_int(out, g.score_left);
    out += ") (sr ";
    detail::append_int(out, g.score_right);
    out += ") (t ";
    append_fixed2(out, g.game_time);
    out += ") (pm ";
    out += g.play_mode;
    out += "))";
  }
  // NOTE: no recording holds a hear; it is placed with the other agent-wide perceptors.
  for (const auto& h : p.hears) {
    out += "(hear ";
    if (h.team) {
      out += *h.team;
      out.push_back(' ');
    }
    append_fixed2(out, h.time);
    out.push_back(' ');
    if (h.self) {
      out += "self";
    } else {
      append_fixed2(out, rad_to_deg(h.direction));
    }
    out.push_back(' ');
    out += h.message;
    out.push_back(')');
  }
  // inertial sensors
  for (const auto& g : p.gyros) {
    out += "(GYR (n ";
    out += g.name;
    out += ") (rt ";
    append_vec3_fixed2(out, {rad_to_deg(g.rate[0]), rad_to_deg(g.rate[1]), rad_to_deg(g.rate[2])});
    out += "))";
  }
  for (const auto& a : p.accels) {
    out += "(ACC (n ";
    out += a.name;
    out += ") (a ";
    append_vec3_fixed2(out, a.accel);
    out += "))";
  }
  // joints, with FRPs and See in their scene-graph places
  std::size_t frp_done = 0;  // bit i: frps[i] written (at most 64 tracked)
  bool see_done = !p.vision.has_value();
  for (const auto& j : p.joints) {
    for (std::size_t i = 0; i < p.frps.size() && i < 64; ++i) {
      if (!(frp_done & (std::size_t{1} << i)) && frp_anchor_joint(p.frps[i].name) == j.name) {
        append_frp(out, p.frps[i]);
        frp_done |= std::size_t{1} << i;
      }
    }
    out += "(HJ (n ";
    out += j.name;
    out += ") (ax ";
    append_fixed2(out, rad_to_deg(j.angle));
    out += "))";
    if (!see_done && j.name == "hj2") {
      append_see(out, *p.vision);
      see_done = true;
    }
  }
  for (std::size_t i = 0; i < p.frps.size(); ++i) {
    if (i >= 64 || !(frp_done & (std::size_t{1} << i))) append_frp(out, p.frps[i]);
  }
  if (!see_done) append_see(out, *p.vision);
  for (const auto& u : p.unknown) print_sexp(u, out);
}

std::string format_perception(const Perception& p) {
  std::string out;
  out.reserve(2048);
  format_perception(p, out);
  return out;
}

}  // namespace gs::proto
