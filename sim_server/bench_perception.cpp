// gs-bench-perception: cost of turning a robot's sim::physics::Perception into the wire text, per agent
// and cycle, as Server::send_perception does it. The scene: 11 robots (6 left, 5 right) on a
// circle of 3 m around the ball, each facing the centre, heads panning a little, so that every
// See holds most of the other robots (~8 of 10: with a 120 degree cone no placement lets all 11
// see all others; each robot misses its two neighbours); a See every third cycle, ground truth
// on, the game in PlayOn. Perceptions of 60 cycles are recorded first, then each path turns all
// of them into text, over and over, for CPU_SECONDS:
//   fresh   the library through the old call shape (a fresh proto::Perception per message);
//   reused  the library reusing one proto::Perception per agent;
//   reused+spare  the same with a PerceptionSpare per agent too (a See's memory kept between Sees).
// Every path writes into one reused string per agent, as the server does. The three texts are
// compared byte for byte first; the program fails (exit 1) when they differ. Times are CPU time
// of this thread, in µs per message (one agent, one cycle).
//   gs-bench-perception [CPU_SECONDS_PER_PATH]   (default 1)
//
// The baseline, kept as recorded figures (no copy of old library code): until e30ef8b this
// program also timed `legacy`, a verbatim copy of to_wire (now to_message) and format_perception as they were
// at 41229fb (before feef6ef, the reuse path: a fresh proto::Perception per message and
// std::to_chars for every number). Its figures, us per message, in one run with the others:
//   feef6ef's run (its commit message):        legacy 8.4                      reused+spare 1.8
//   e30ef8b, 2 s a path, load average 13.6:    legacy 10.29, fresh 3.64, reused 4.10, reused+spare 3.03
// To time the old code again, build gs-bench-perception at e30ef8b (git worktree add DIR e30ef8b).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "proto/agent_messages.hpp"
#include "sim_server/net/perception_message.hpp"
#include "sim_server/physics/sim_model.hpp"
#include "sim_server/physics/world.hpp"

namespace {

using namespace gs;

// ---- the scene ------------------------------------------------------------------------------------

constexpr int kRobots = 11;
constexpr int kCycles = 60;  // 20 Sees per robot

struct Message {
  const sim::physics::Perception* perception;
  const model::RobotType* type;
  std::size_t agent;
  std::optional<sim::net::Identity> announce;
};

struct Scene {
  std::vector<sim::physics::Perception> perceptions;  // cycle-major: all robots of cycle 0, then cycle 1, ...
  std::vector<Message> messages;
  std::array<std::string, 2> team_names{"Probe", "Opponent"};
  sim::game::GameState game;  // PlayOn
  std::size_t sees = 0;
  std::size_t players_seen = 0;
};

Scene record_scene(const sim::physics::SimModel& model, sim::physics::World& world) {
  Scene s;
  std::vector<sim::physics::RobotId> ids;
  std::vector<sim::net::Identity> who;
  for (int i = 0; i < kRobots; ++i) {
    const sim::physics::Team team = i % 2 == 0 ? sim::physics::Team::left : sim::physics::Team::right;
    const int unum = i / 2 + 1;
    ids.push_back(world.add_robot(0, team, unum));
    who.push_back({unum, team});
    const double a = 2.0 * std::numbers::pi * i / kRobots;
    world.reset_robot(ids.back(), 3.0 * std::cos(a), 3.0 * std::sin(a), a + std::numbers::pi);
  }
  s.game.play_mode = sim::game::PlayMode::play_on;
  const int he1 = model.robots.type(0).joint_index("he1");
  s.perceptions.reserve(static_cast<std::size_t>(kRobots * kCycles));
  for (int c = 0; c < kCycles; ++c) {
    for (std::size_t i = 0; i < ids.size(); ++i)  // heads pan a little, as a searching agent's do
      world.set_effector(ids[i], he1, 0.5 * std::sin(2.0 * std::numbers::pi * (c + 5.0 * static_cast<double>(i)) / 60.0));
    world.step();
    for (sim::physics::RobotId id : ids) s.perceptions.push_back(world.perception(id));
  }
  for (std::size_t k = 0; k < s.perceptions.size(); ++k) {
    const std::size_t agent = k % ids.size();
    std::optional<sim::net::Identity> announce;
    if (k < ids.size()) announce = who[agent];  // the first GS after init
    s.messages.push_back({&s.perceptions[k], &world.robot_model(ids[agent]), agent, announce});
    if (s.perceptions[k].vision) {
      ++s.sees;
      s.players_seen += s.perceptions[k].vision->players.size();
    }
  }
  return s;
}

// ---- the paths ----------------------------------------------------------------------------------

struct Agents {
  std::vector<std::string> out = std::vector<std::string>(kRobots);
  std::vector<proto::Perception> wire = std::vector<proto::Perception>(kRobots);
  std::vector<sim::net::PerceptionSpare> spare = std::vector<sim::net::PerceptionSpare>(kRobots);
};

const std::string& send_fresh(const Scene& s, const Message& m, Agents& a) {
  proto::Perception p = sim::net::to_message(*m.perception, s.game, *m.type, m.announce, s.team_names);
  std::string& out = a.out[m.agent];
  out.clear();
  proto::format_perception(p, out);
  return out;
}

// NOTE: what Server::send_perception does with the Agent's `wire`, `wire_spare` and `out`
const std::string& send_reuse(const Scene& s, const Message& m, Agents& a) {
  proto::Perception& p = a.wire[m.agent];
  sim::net::to_message(*m.perception, s.game, *m.type, m.announce, s.team_names, p, &a.spare[m.agent]);
  std::string& out = a.out[m.agent];
  out.clear();
  proto::format_perception(p, out);
  return out;
}

// the same without a PerceptionSpare: a See's vectors are allocated anew every third cycle
const std::string& send_reuse_no_spare(const Scene& s, const Message& m, Agents& a) {
  proto::Perception& p = a.wire[m.agent];
  sim::net::to_message(*m.perception, s.game, *m.type, m.announce, s.team_names, p);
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
  const sim::physics::SimModel model = sim::physics::make_sim_model();
  sim::physics::WorldOptions options;
  options.robot_collisions = false;
  sim::physics::World world(model, options);
  const Scene scene = record_scene(model, world);

  // the same bytes from every path, each message in turn (the reuse path sees every change of
  // content: with and without See, FRP, the announcing first GS)
  Agents fresh_agents, reuse_agents, no_spare_agents;
  std::size_t bytes = 0;
  for (std::size_t k = 0; k < scene.messages.size(); ++k) {
    const Message& m = scene.messages[k];
    const std::string& a = send_fresh(scene, m, fresh_agents);
    const std::string& b = send_reuse(scene, m, reuse_agents);
    const std::string& c = send_reuse_no_spare(scene, m, no_spare_agents);
    if (a != b || a != c) {
      std::fprintf(stderr, "message %zu (agent %zu): the paths' bytes differ\nfresh:  %s\nreuse:  %s\nno spare: %s\n",
                   k, m.agent, a.c_str(), b.c_str(), c.c_str());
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

  const double t_fresh = time_path(scene, seconds, send_fresh);
  const double t_no_spare = time_path(scene, seconds, send_reuse_no_spare);
  const double t_reuse = time_path(scene, seconds, send_reuse);
  std::printf("fresh   (a fresh Perception per message)         %7.3f us/msg\n", t_fresh);
  std::printf("reused  (one Perception per agent)               %7.3f us/msg\n", t_no_spare);
  std::printf("reused+spare (as Server::send_perception does)   %7.3f us/msg\n", t_reuse);
  std::printf("(the code before the reuse path: recorded figures at the head of sim_server/bench_perception.cpp)\n");
  return 0;
}
