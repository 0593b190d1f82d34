#include "sim_server/net/server.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <future>
#include <spdlog/sinks/ostream_sink.h>
#include <sstream>
#include <thread>

#include "common/net/blocking_client.hpp"
#include "proto/agent_messages.hpp"
#include "proto/framing.hpp"
#include "proto/monitor_messages.hpp"

using namespace std::chrono_literals;
using gs::net::BlockingClient;
namespace proto = gs::proto;

namespace {

const gs::sim::physics::SimModel& sim_model() {
  static const gs::sim::physics::SimModel model = gs::sim::physics::make_sim_model();
  return model;
}

// A gaitswarm-sim server on 127.0.0.1 with ports 0, on its own thread; its log goes to a string.
struct TestServer {
  gs::net::asio::io_context io;
  std::ostringstream log_text;
  std::shared_ptr<spdlog::logger> log;
  std::unique_ptr<gs::sim::net::Server> server;
  std::thread thread;

  explicit TestServer(gs::sim::net::ServerOptions options, gs::sim::physics::WorldOptions world = {}) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text);
    log = std::make_shared<spdlog::logger>("net-test", sink);
    log->set_level(spdlog::level::info);
    options.bind = "127.0.0.1";
    options.agent_port = 0;
    options.monitor_port = 0;
    server = std::make_unique<gs::sim::net::Server>(io, sim_model(), world, options, log);
    server->start();
    thread = std::thread([this] { io.run(); });
  }
  ~TestServer() {
    gs::net::asio::post(io, [this] { server->stop(); });
    thread.join();
  }
  // runs fn on the server's thread and returns its result
  template <class F>
  auto on_server(F fn) {
    std::packaged_task<decltype(fn())()> task(fn);
    auto result = task.get_future();
    gs::net::asio::post(io, [&task] { task(); });
    return result.get();
  }
  std::string logged() {
    return on_server([this] { return log_text.str(); });
  }
};

gs::sim::net::ServerOptions sync_options(std::chrono::milliseconds timeout = 2000ms) {
  gs::sim::net::ServerOptions o;
  o.sync = true;
  o.sync_timeout = timeout;
  return o;
}

// A well-behaved agent: scene (answered at once), then init with (syn), then one reply per
// perception. Several agents join together (join_all) so that they step in lockstep.
struct TestAgent {
  BlockingClient client;
  proto::Perception last;
  std::string team;
  int unum;

  TestAgent(unsigned short port, std::string team_name, int number = 0, int type = 0)
      : client("127.0.0.1", port, 2s), team(std::move(team_name)), unum(number) {
    proto::SceneCommand scene{type == 0 ? "rsg/agent/nao/nao.rsg" : "rsg/agent/nao/nao_hetero.rsg",
                              type == 0 ? std::nullopt : std::optional<int>(type)};
    client.send(proto::format_commands({scene}), 1s);
    read();
  }
  void join() { client.send(proto::format_commands({proto::InitCommand{unum, team}, proto::SynCommand{}}), 1s); }
  const proto::Perception& read(std::chrono::milliseconds timeout = 3s) {
    auto parsed = proto::parse_perception(client.receive(timeout));
    REQUIRE(parsed);
    last = std::move(parsed).value();
    return last;
  }
  void reply(std::vector<proto::Command> commands = {}) {
    commands.emplace_back(proto::SynCommand{});
    client.send(proto::format_commands(commands), 1s);
  }
  double time() const { return last.time.value_or(-1.0); }
};

// every agent sends init + (syn) and reads two cycles: an init acts like an effector, so its
// number and side come in the second perception after it (agent_nao.txt: init in reply to
// perception 1, (unum 1) (team left) in perception 3)
void join_all(std::initializer_list<TestAgent*> agents) {
  for (auto* a : agents) a->join();
  for (auto* a : agents) a->read();
  for (auto* a : agents) a->reply();
  for (auto* a : agents) a->read();
}

}  // namespace

TEST_CASE("an agent creates a robot and its hinge joints follow the effectors", "[e2e][net]") {
  TestServer server(sync_options());
  TestAgent agent(server.server->agent_port(), "Probe");
  REQUIRE(agent.last.joints.size() == 22);
  CHECK(agent.last.joints[0].name == "hj1");
  CHECK(agent.last.joints[21].name == "llj6");
  // the second GS after init carries the number and side (not the first, not later ones)
  agent.join();
  agent.read();
  REQUIRE(agent.last.game);
  CHECK_FALSE(agent.last.game->unum.has_value());
  agent.reply();
  agent.read();
  REQUIRE(agent.last.game);
  CHECK(agent.last.game->unum == 1);
  CHECK(agent.last.game->team == proto::Side::left);
  agent.reply({proto::BeamCommand{-5.0, 0.0, 0.0}});
  agent.read();
  CHECK_FALSE(agent.last.game->unum.has_value());

  // drive the neck at 1 rad/s for 25 cycles: hj1 moves 1 rad/s * 0.02 s per cycle
  const double before = agent.last.joint("hj1")->angle;
  for (int c = 0; c < 25; ++c) {
    agent.reply({proto::HingeCommand{"he1", 1.0}});
    agent.read();
  }
  const double moved = agent.last.joint("hj1")->angle - before;
  // the first command acts one cycle late (the real server's latency): 24 +- 1 cycles of motion
  CHECK(moved == Approx(24 * 0.02).margin(0.03));

  // time advances by one cycle per perception
  const double t0 = agent.time();
  agent.reply();
  agent.read();
  CHECK(agent.time() - t0 == Approx(0.02).margin(1e-6));
}

TEST_CASE("two agents step together, a silent one is stepped past, then dropped", "[e2e][net]") {
  TestServer server(sync_options(300ms));
  TestAgent a(server.server->agent_port(), "A");
  TestAgent b(server.server->agent_port(), "A");
  join_all({&a, &b});
  // unum 0 takes the next free number: 1 and 2, in the order the inits arrived
  CHECK(a.last.game->unum.value_or(0) + b.last.game->unum.value_or(0) == 3);
  CHECK(a.last.game->unum != b.last.game->unum);
  // lockstep: both see the same times
  for (int c = 0; c < 10; ++c) {
    a.reply();
    b.reply();
    a.read();
    b.read();
    CHECK(a.time() == b.time());
  }
  // b goes silent: a's next perception comes only after the timeout
  const auto t0 = std::chrono::steady_clock::now();
  a.reply();
  a.read(2s);
  const auto waited = std::chrono::steady_clock::now() - t0;
  CHECK(waited >= 280ms);
  CHECK(waited < 1500ms);
  // still silent for a second timeout: b is dropped and a runs freely
  a.reply();
  a.read(2s);
  for (int c = 0; c < 20; ++c) {
    a.reply();
    a.read(200ms);
  }
  CHECK(server.on_server([&] { return server.server->world().robots().size(); }) == 1);
  CHECK_THAT(server.logged(), Catch::Contains("silent for 600 ms"));
}

TEST_CASE("an agent that disconnects takes its robot out of the world", "[e2e][net]") {
  TestServer server(sync_options());
  TestAgent a(server.server->agent_port(), "A");
  {
    TestAgent b(server.server->agent_port(), "B");
    join_all({&a, &b});
    // two team names: one plays left, the other right (whichever init arrived first is left)
    REQUIRE(a.last.game->team);
    REQUIRE(b.last.game->team);
    CHECK(*a.last.game->team != *b.last.game->team);
    CHECK(server.on_server([&] { return server.server->world().robots().size(); }) == 2);
    b.client.close();
  }
  // a keeps going
  for (int c = 0; c < 10; ++c) {
    a.reply();
    a.read(1s);
  }
  CHECK(server.on_server([&] { return server.server->world().robots().size(); }) == 1);
}

TEST_CASE("trainer commands move a robot and the ball, the state stream shows it", "[e2e][net]") {
  TestServer server(sync_options());
  TestAgent agent(server.server->agent_port(), "T");
  join_all({&agent});
  BlockingClient monitor("127.0.0.1", server.server->monitor_port(), 2s);
  auto first = proto::parse_monitor_message(monitor.receive(2s));
  REQUIRE(first);
  REQUIRE(first.value().scene);
  CHECK(first.value().header.setting("FieldLength") == 30.0);

  // (in PlayOn: in BeforeKickOff the ball is held at the centre spot)
  monitor.send(proto::format_trainer_commands(
                   {proto::PlayModeCommand{"PlayOn"},
                    proto::AgentCommand{1, proto::Side::left, proto::AgentMove{{-3.0, 2.0, 0.45}, 0.0}, std::nullopt, std::nullopt},
                    proto::BallCommand{proto::Vec3{1.0, -1.0, 0.042}, std::nullopt}}),
               1s);
  // a few cycles; keep the latest full state and apply updates to it
  proto::SceneGraph graph = *first.value().scene;
  for (int c = 0; c < 5; ++c) {
    agent.reply();
    agent.read();
    while (auto text = monitor.try_receive(50ms)) {
      auto m = proto::parse_monitor_message(*text);
      REQUIRE(m);
      if (!m.value().scene) continue;
      if (m.value().scene->full)
        graph = *m.value().scene;
      else
        REQUIRE_FALSE(proto::apply_scene_update(graph, *m.value().scene));
    }
  }
  bool saw_ball = false, saw_torso = false;
  for (const auto& mp : proto::mesh_poses(graph)) {
    if (mp.mesh == "models/soccerball.obj") {
      saw_ball = true;
      CHECK(mp.world[12] == Approx(1.0).margin(0.05));
      CHECK(mp.world[13] == Approx(-1.0).margin(0.05));
    }
    if (mp.mesh == "models/naobody0.obj") {
      saw_torso = true;
      CHECK(mp.world[12] == Approx(-3.0).margin(0.05));
      CHECK(mp.world[13] == Approx(2.0).margin(0.05));
    }
  }
  CHECK(saw_ball);
  CHECK(saw_torso);
}

TEST_CASE("in BeforeKickOff the ball goes back to the centre spot, as the real server's rules put it", "[e2e][net]") {
  gs::sim::physics::WorldOptions world;
  world.ground_truth_ball = true;
  TestServer server(sync_options(), world);
  TestAgent agent(server.server->agent_port(), "T");
  join_all({&agent});
  BlockingClient monitor("127.0.0.1", server.server->monitor_port(), 2s);
  // kicked away in PlayOn, then BeforeKickOff again (UT Austin Villa's kick task resets so)
  monitor.send(proto::format_trainer_commands({proto::PlayModeCommand{"PlayOn"},
                                               proto::BallCommand{proto::Vec3{2.0, 1.0, 0.042}, proto::Vec3{1.0, 0.0, 0.0}}}),
               1s);
  // the ball in the next See (ground truth)
  auto ball = [&] {
    for (int c = 0; c < 6; ++c) {
      agent.reply();
      agent.read();
      while (monitor.try_receive(10ms)) {
      }
      if (c >= 2 && agent.last.vision && agent.last.vision->ballpos) return *agent.last.vision->ballpos;
    }
    FAIL("no See with the ball in 6 cycles");
    return proto::Vec3{};
  };
  CHECK(ball()[0] > 2.0);
  monitor.send(proto::format_trainer_commands({proto::PlayModeCommand{"BeforeKickOff"}}), 1s);
  const proto::Vec3 at = ball();
  CHECK(at[0] == Approx(0.0).margin(1e-3));
  CHECK(at[1] == Approx(0.0).margin(1e-3));
}

TEST_CASE("bad input costs only its own session, a good agent misses no cycle", "[e2e][net]") {
  gs::sim::net::ServerOptions options = sync_options(500ms);
  options.max_frame = 4096;
  options.stall_timeout = 300ms;
  TestServer server(options);
  TestAgent good(server.server->agent_port(), "Good");
  TestAgent sloppy(server.server->agent_port(), "Good");
  join_all({&good, &sloppy});
  std::vector<double> times{good.time()};
  auto raw = [&](std::string_view bytes) {
    auto s = std::make_unique<gs::net::asio::ip::tcp::socket>(server.io);
    s->connect({gs::net::asio::ip::make_address("127.0.0.1"), server.server->agent_port()});
    gs::net::asio::write(*s, gs::net::asio::buffer(bytes.data(), bytes.size()));
    return s;
  };

  // a malformed message, then an unknown effector: skipped, the sender stays
  sloppy.client.send("(he1 0.5", 1s);
  sloppy.client.send("(lle9 1.0)", 1s);
  // an oversized frame: that session closes
  auto huge = raw(std::string("\x00\x10\x00\x00", 4));
  // half a frame, then nothing: closed after the stall timeout
  auto half = raw(std::string("\x00\x00\x00\x40(scene", 10));
  // a flood of messages within one cycle: closed
  BlockingClient flood("127.0.0.1", server.server->agent_port(), 1s);
  // NOTE: the server may close the flood before the last of them is written (on a quiet machine it
  // did, in 3 of 4 runs): the sender then sees a broken pipe, which is the point
  int flooded = 0;
  try {
    for (; flooded < 100; ++flooded) flood.send("(he1 0)", 1s);
  } catch (const std::exception& e) {
    CAPTURE(flooded, e.what());
    CHECK(flooded > 0);
  }

  // the sloppy agent keeps cycling too, so that the world does not wait for it; go on until the
  // stalled peer's timeout has passed
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 800ms) {
    sloppy.reply();
    good.reply();
    sloppy.read(3s);
    good.read(3s);
    times.push_back(good.time());
  }
  for (std::size_t i = 1; i < times.size(); ++i) CHECK(times[i] - times[i - 1] == Approx(0.02).margin(1e-6));

  const std::string log = server.logged();
  CHECK_THAT(log, Catch::Contains("does not parse"));
  CHECK_THAT(log, Catch::Contains("unknown effector 'lle9'"));
  CHECK_THAT(log, Catch::Contains("framing error"));
  CHECK_THAT(log, Catch::Contains("stalled"));
  CHECK_THAT(log, Catch::Contains("flooding"));
  // only the two good agents keep robots (the flood agent never made one)
  CHECK(server.on_server([&] { return server.server->world().robots().size(); }) == 2);
}

TEST_CASE("real-time mode paces cycles by the wall clock without waiting for syn", "[e2e][net]") {
  gs::sim::net::ServerOptions options;  // the default: real-time
  TestServer server(options);
  TestAgent agent(server.server->agent_port(), "RT");
  agent.join();
  agent.read();
  // an agent that never sends (syn) still gets one perception per 20 ms cycle
  const auto t0 = std::chrono::steady_clock::now();
  const double sim0 = agent.time();
  for (int c = 0; c < 25; ++c) agent.read(1s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double simulated = agent.time() - sim0;
  CHECK(simulated == Approx(0.5).margin(1e-6));
  // 25 cycles of 20 ms; loose bounds: the machine may be busy
  CHECK(wall > 0.35);
  CHECK(wall < 1.5);
}

namespace {
// three agents in sync mode drive their joints for 150 cycles; every byte they were sent
std::vector<std::string> scripted_session(int threads) {
  gs::sim::physics::WorldOptions world;
  world.robot_collisions = false;
  world.ground_truth = true;
  world.vision_noise = true;  // noise draws in robot order
  world.threads = threads;
  TestServer server(sync_options(), world);
  std::vector<std::unique_ptr<BlockingClient>> agents;
  std::vector<std::string> seen(3);
  for (int i = 0; i < 3; ++i) {  // one after the other, so that robot ids follow the agents
    agents.push_back(std::make_unique<BlockingClient>("127.0.0.1", server.server->agent_port(), 2s));
    agents.back()->send(proto::format_commands({proto::SceneCommand{"rsg/agent/nao/nao.rsg", std::nullopt}}), 1s);
    seen[static_cast<std::size_t>(i)] += agents.back()->receive(3s);
  }
  for (int i = 0; i < 3; ++i)
    agents[static_cast<std::size_t>(i)]->send(
        proto::format_commands({proto::InitCommand{i + 1, "Same"}, proto::BeamCommand{-3.0, -4.0 + 3.0 * i, 0.0},
                                proto::SynCommand{}}),
        1s);
  for (int c = 0; c < 150; ++c) {
    for (std::size_t i = 0; i < 3; ++i) seen[i] += agents[i]->receive(3s);
    for (std::size_t i = 0; i < 3; ++i) {
      const double s = std::sin(0.1 * c * static_cast<double>(i + 1));
      agents[i]->send(proto::format_commands({proto::HingeCommand{"he1", 2.0 * s}, proto::HingeCommand{"lae1", -3.0 * s},
                                              proto::HingeCommand{"rle3", 1.5 * s}, proto::HingeCommand{"lle4", -s},
                                              proto::SynCommand{}}),
                      1s);
    }
  }
  return seen;
}
}  // namespace

TEST_CASE("agents are sent the same bytes whether the server steps on one thread or two", "[e2e][net]") {
  const auto one = scripted_session(1);
  const auto two = scripted_session(2);
  REQUIRE(one.size() == two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    INFO("agent " << i + 1);
    CHECK(one[i].size() > 150 * 500);
    CHECK(one[i] == two[i]);
  }
  // and the heads did turn: hj1 reads (-)0.00 in only a few of the 151 perceptions
  auto at_zero = [](const std::string& text) {
    std::size_t n = 0;
    for (const std::string zero : {"(HJ (n hj1) (ax 0.00))", "(HJ (n hj1) (ax -0.00))"})
      for (auto at = text.find(zero); at != std::string::npos; at = text.find(zero, at + 1)) ++n;
    return n;
  };
  CHECK(at_zero(one[0]) < 20);
}
