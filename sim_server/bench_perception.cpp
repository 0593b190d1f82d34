// gs-bench-perception: cost of turning a robot's sim::Perception into the wire text, per agent
// and cycle, as Server::send_perception does it. The scene: 11 robots (6 left, 5 right) on a
// circle of 3 m around the ball, each facing the centre, heads panning a little, so that every
// See holds most of the other robots (~8 of 10: with a 120 degree cone no placement lets all 11
// see all others; each robot misses its two neighbours); a See every third cycle, ground truth on. Perceptions of 60 cycles are recorded
// first, then each path turns all of them into text, over and over, for CPU_SECONDS:
//   legacy  the code before the reuse path, copied here: a fresh proto::Perception per message
//           and std::to_chars for every number;
//   fresh   today's library through the old call shape (a fresh proto::Perception per message);
//   reused  today's library reusing one proto::Perception per agent;
//   reused+spare  the same with a PerceptionSpare per agent too (a See's memory kept between Sees).
// Every path writes into one reused string per agent, as the server does. The four texts are
// compared byte for byte first; the program fails (exit 1) when they differ. Times are CPU time
// of this thread, in µs per message (one agent, one cycle).
//   gs-bench-perception [CPU_SECONDS_PER_PATH]   (default 1)
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "proto/agent_messages.hpp"
#include "proto/units.hpp"
#include "sim_server/net/perception_wire.hpp"
#include "sim_server/physics/sim_model.hpp"
#include "sim_server/physics/world.hpp"

namespace {

using namespace gs;

// ---- the code before the reuse path (to_wire and format_perception, verbatim but for names) ----
namespace legacy {

proto::Vec3 vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
proto::Polar polar(const sim::Polar& p) { return {p.dist, p.theta, p.phi}; }

proto::Perception to_wire(const sim::Perception& p, const model::RobotType& type,
                          const std::optional<simnet::Identity>& announce, const std::array<std::string, 2>& team_names) {
  proto::Perception out;
  out.time = p.time;
  proto::GameState gs;
  gs.score_left = p.game.score_left;
  gs.score_right = p.game.score_right;
  gs.game_time = p.game.game_time;
  gs.play_mode = std::string(sim::play_mode_name(p.game.play_mode));
  if (announce) {
    gs.unum = announce->unum;
    gs.team = simnet::to_wire(announce->team);
  }
  out.game = std::move(gs);
  out.gyros.push_back({"torso", vec(p.gyro)});
  out.accels.push_back({"torso", vec(p.acc)});
  out.joints.reserve(type.joints.size());
  for (std::size_t i = 0; i < type.joints.size() && i < p.joint_angles.size(); ++i)
    out.joints.push_back({type.joints[i].perceptor, p.joint_angles[i]});
  for (const auto& f : p.frp) out.frps.push_back({f.name, vec(f.centre), vec(f.force)});
  if (p.vision) {
    proto::Vision v;
    for (const auto& o : p.vision->objects) v.objects.push_back({o.name, polar(o.pos)});
    for (const auto& pl : p.vision->players) {
      proto::SeenPlayer sp;
      sp.team = team_names[pl.team == sim::Team::left ? 0 : 1];
      sp.id = pl.unum;
      for (const auto& part : pl.parts) sp.parts.push_back({part.name, polar(part.pos)});
      v.players.push_back(std::move(sp));
    }
    for (const auto& l : p.vision->lines) v.lines.push_back({polar(l.begin), polar(l.end)});
    if (p.vision->my_pos) v.mypos = vec(*p.vision->my_pos);
    if (p.vision->my_orien) v.myorien = *p.vision->my_orien;
    if (p.vision->ball_pos) v.ballpos = vec(*p.vision->ball_pos);
    out.vision = std::move(v);
  }
  return out;
}

template <class... Args>
void append_chars(std::string& out, Args... args) {
  char buf[512];
  const auto r = std::to_chars(buf, buf + sizeof buf, args...);
  if (r.ec != std::errc()) throw std::logic_error("append_chars: number buffer too small");
  out.append(buf, r.ptr);
}
void append_fixed2(std::string& out, double v) { append_chars(out, v, std::chars_format::fixed, 2); }
void append_int(std::string& out, long long v) { append_chars(out, v); }

void append_vec3_fixed2(std::string& out, const proto::Vec3& v) {
  append_fixed2(out, v[0]);
  out.push_back(' ');
  append_fixed2(out, v[1]);
  out.push_back(' ');
  append_fixed2(out, v[2]);
}

void append_polar(std::string& out, const proto::Polar& p) {
  out += "(pol ";
  append_fixed2(out, p.distance);
  out.push_back(' ');
  append_fixed2(out, proto::rad_to_deg(p.theta));
  out.push_back(' ');
  append_fixed2(out, proto::rad_to_deg(p.phi));
  out.push_back(')');
}

void append_object(std::string& out, const proto::SeenObject& o) {
  out.push_back('(');
  out += o.name;
  out.push_back(' ');
  append_polar(out, o.pol);
  out.push_back(')');
}

void append_see(std::string& out, const proto::Vision& v) {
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
      append_int(out, *p.id);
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
    append_fixed2(out, proto::rad_to_deg(*v.myorien));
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
    proto::print_sexp(u, out);
  }
  out.push_back(')');
}

void append_frp(std::string& out, const proto::ForceResistance& f) {
  out += "(FRP (n ";
  out += f.name;
  out += ") (c ";
  append_vec3_fixed2(out, f.centre);
  out += ") (f ";
  append_vec3_fixed2(out, f.force);
  out += "))";
}

std::string_view frp_anchor_joint(std::string_view frp) {
  if (frp == "lf") return "llj6";
  if (frp == "rf") return "rlj6";
  if (frp == "lf1") return "llj7";
  if (frp == "rf1") return "rlj7";
  return {};
}

void format_perception(const proto::Perception& p, std::string& out) {
  if (p.time) {
    out += "(time (now ";
    append_fixed2(out, *p.time);
    out += "))";
  }
  if (p.game) {
    const proto::GameState& g = *p.game;
    out += "(GS ";
    if (g.unum) {
      out += "(unum ";
      append_int(out, *g.unum);
      out += ") ";
    }
    if (g.team) out += *g.team == proto::Side::left ? "(team left) " : "(team right) ";
    out += "(sl ";
    append_int(out, g.score_left);
    out += ") (sr ";
    append_int(out, g.score_right);
    out += ") (t ";
    append_fixed2(out, g.game_time);
    out += ") (pm ";
    out += g.play_mode;
    out += "))";
  }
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
      append_fixed2(out, proto::rad_to_deg(h.direction));
    }
    out.push_back(' ');
    out += h.message;
    out.push_back(')');
  }
  for (const auto& g : p.gyros) {
    out += "(GYR (n ";
    out += g.name;
    out += ") (rt ";
    append_vec3_fixed2(out, {proto::rad_to_deg(g.rate[0]), proto::rad_to_deg(g.rate[1]), proto::rad_to_deg(g.rate[2])});
    out += "))";
  }
  for (const auto& a : p.accels) {
    out += "(ACC (n ";
    out += a.name;
    out += ") (a ";
    append_vec3_fixed2(out, a.accel);
    out += "))";
  }
  std::size_t frp_done = 0;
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
    append_fixed2(out, proto::rad_to_deg(j.angle));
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
  for (const auto& u : p.unknown) proto::print_sexp(u, out);
}

}  // namespace legacy

// ---- the scene ------------------------------------------------------------------------------------

constexpr int kRobots = 11;
constexpr int kCycles = 60;  // 20 Sees per robot

struct Message {
  const sim::Perception* perception;
  const model::RobotType* type;
  std::size_t agent;
  std::optional<simnet::Identity> announce;
};

struct Scene {
  std::vector<sim::Perception> perceptions;  // cycle-major: all robots of cycle 0, then cycle 1, ...
  std::vector<Message> messages;
  std::array<std::string, 2> team_names{"Probe", "Opponent"};
  std::size_t sees = 0;
  std::size_t players_seen = 0;
};

Scene record_scene(const sim::SimModel& model, sim::World& world) {
  Scene s;
  std::vector<sim::RobotId> ids;
  std::vector<simnet::Identity> who;
  for (int i = 0; i < kRobots; ++i) {
    const sim::Team team = i % 2 == 0 ? sim::Team::left : sim::Team::right;
    const int unum = i / 2 + 1;
    ids.push_back(world.add_robot(0, team, unum));
    who.push_back({unum, team});
    const double a = 2.0 * std::numbers::pi * i / kRobots;
    world.reset_robot(ids.back(), 3.0 * std::cos(a), 3.0 * std::sin(a), a + std::numbers::pi);
  }
  world.game_state().play_mode = sim::PlayMode::play_on;
  const int he1 = model.robots.type(0).joint_index("he1");
  s.perceptions.reserve(static_cast<std::size_t>(kRobots * kCycles));
  for (int c = 0; c < kCycles; ++c) {
    for (std::size_t i = 0; i < ids.size(); ++i)  // heads pan a little, as a searching agent's do
      world.set_effector(ids[i], he1, 0.5 * std::sin(2.0 * std::numbers::pi * (c + 5.0 * static_cast<double>(i)) / 60.0));
    world.step();
    for (sim::RobotId id : ids) s.perceptions.push_back(world.perception(id));
  }
  for (std::size_t k = 0; k < s.perceptions.size(); ++k) {
    const std::size_t agent = k % ids.size();
    std::optional<simnet::Identity> announce;
    if (k < ids.size()) announce = who[agent];  // the first GS after init
    s.messages.push_back({&s.perceptions[k], &world.robot_model(ids[agent]), agent, announce});
    if (s.perceptions[k].vision) {
      ++s.sees;
      s.players_seen += s.perceptions[k].vision->players.size();
    }
  }
  return s;
}

// ---- the three paths ----------------------------------------------------------------------------

struct Agents {
  std::vector<std::string> out = std::vector<std::string>(kRobots);
  std::vector<proto::Perception> wire = std::vector<proto::Perception>(kRobots);
  std::vector<simnet::PerceptionSpare> spare = std::vector<simnet::PerceptionSpare>(kRobots);
};

const std::string& send_legacy(const Scene& s, const Message& m, Agents& a) {
  proto::Perception p = legacy::to_wire(*m.perception, *m.type, m.announce, s.team_names);
  std::string& out = a.out[m.agent];
  out.clear();
  legacy::format_perception(p, out);
  return out;
}

const std::string& send_fresh(const Scene& s, const Message& m, Agents& a) {
  proto::Perception p = simnet::to_wire(*m.perception, *m.type, m.announce, s.team_names);
  std::string& out = a.out[m.agent];
  out.clear();
  proto::format_perception(p, out);
  return out;
}

// NOTE: what Server::send_perception does with the Agent's `wire`, `wire_spare` and `out`
const std::string& send_reuse(const Scene& s, const Message& m, Agents& a) {
  proto::Perception& p = a.wire[m.agent];
  simnet::to_wire(*m.perception, *m.type, m.announce, s.team_names, p, &a.spare[m.agent]);
  std::string& out = a.out[m.agent];
  out.clear();
  proto::format_perception(p, out);
  return out;
}

// the same without a PerceptionSpare: a See's vectors are allocated anew every third cycle
const std::string& send_reuse_no_spare(const Scene& s, const Message& m, Agents& a) {
  proto::Perception& p = a.wire[m.agent];
  simnet::to_wire(*m.perception, *m.type, m.announce, s.team_names, p);
  std::string& out = a.out[m.agent];
  out.clear();
  proto::format_perception(p, out);
  return out;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// µs of CPU per message: passes over all messages until `seconds` have passed
template <class F>
double time_path(const Scene& s, double seconds, F&& send) {
  Agents agents;
  std::size_t sink = 0;
  for (const Message& m : s.messages) sink += send(s, m, agents).size();  // warm up
  std::size_t n = 0;
  const double start = cpu_seconds();
  double elapsed = 0.0;
  do {
    for (const Message& m : s.messages) sink += send(s, m, agents).size();
    n += s.messages.size();
    elapsed = cpu_seconds() - start;
  } while (elapsed < seconds);
  if (sink == 0) std::puts("");  // keeps the work observable
  return 1e6 * elapsed / static_cast<double>(n);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  const sim::SimModel model = sim::make_sim_model();
  sim::WorldOptions options;
  options.robot_collisions = false;
  sim::World world(model, options);
  const Scene scene = record_scene(model, world);

  // the same bytes from every path, each message in turn (the reuse path sees every change of
  // content: with and without See, FRP, the announcing first GS)
  Agents legacy_agents, fresh_agents, reuse_agents, no_spare_agents;
  std::size_t bytes = 0;
  for (std::size_t k = 0; k < scene.messages.size(); ++k) {
    const Message& m = scene.messages[k];
    const std::string& a = send_legacy(scene, m, legacy_agents);
    const std::string& b = send_fresh(scene, m, fresh_agents);
    const std::string& c = send_reuse(scene, m, reuse_agents);
    const std::string& d = send_reuse_no_spare(scene, m, no_spare_agents);
    if (a != b || a != c || a != d) {
      std::fprintf(stderr, "message %zu (agent %zu): the paths' bytes differ\nlegacy: %s\nfresh:  %s\nreuse:  %s\nno spare: %s\n",
                   k, m.agent, a.c_str(), b.c_str(), c.c_str(), d.c_str());
      return 1;
    }
    bytes += a.size();
  }
  const double msgs = static_cast<double>(scene.messages.size());
  std::printf("%d robots, %d cycles: %zu messages, %zu with See (%.1f players seen on average), %.0f bytes/msg on average; "
              "bytes identical on all paths\n",
              kRobots, kCycles, scene.messages.size(), scene.sees,
              scene.sees > 0 ? static_cast<double>(scene.players_seen) / static_cast<double>(scene.sees) : 0.0,
              static_cast<double>(bytes) / msgs);

  const double t_legacy = time_path(scene, seconds, send_legacy);
  const double t_fresh = time_path(scene, seconds, send_fresh);
  const double t_no_spare = time_path(scene, seconds, send_reuse_no_spare);
  const double t_reuse = time_path(scene, seconds, send_reuse);
  std::printf("legacy  (before: fresh Perception, to_chars)     %7.3f us/msg\n", t_legacy);
  std::printf("fresh   (now, a fresh Perception per message)    %7.3f us/msg  %5.2fx faster than legacy\n", t_fresh,
              t_legacy / t_fresh);
  std::printf("reused  (now, one Perception per agent)          %7.3f us/msg  %5.2fx faster than legacy\n", t_no_spare,
              t_legacy / t_no_spare);
  std::printf("reused+spare (as Server::send_perception should) %7.3f us/msg  %5.2fx faster than legacy\n", t_reuse,
              t_legacy / t_reuse);
  return 0;
}
