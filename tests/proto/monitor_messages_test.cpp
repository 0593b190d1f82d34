#include "proto/monitor_messages.hpp"

#include <catch2/catch.hpp>
#include <numbers>
#include <sstream>

#include "proto/units.hpp"
#include "transcript.hpp"

using namespace gs::proto;
using gs::test::read_transcript;
using gs::test::recorded;

namespace {

// the commands trainer_commands.txt sent, from its "sending on monitor port: ..." lines
std::vector<std::string> recorded_trainer_commands() {
  std::istringstream in(gs::test::read_file("trainer_commands.txt"));
  const std::string mark = "sending on monitor port: ";
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find(mark);
    if (at != std::string::npos) out.push_back(line.substr(at + mark.size()));
  }
  return out;
}

MonitorMessage monitor(int seq) {
  auto m = parse_monitor_message(recorded("monitor.txt", "S2M", seq));
  REQUIRE(m.ok());
  return m.value();
}

const MeshPose* find_mesh(const std::vector<MeshPose>& poses, std::string_view mesh) {
  for (const auto& p : poses) {
    if (p.mesh == mesh) return &p;
  }
  return nullptr;
}

}  // namespace

TEST_CASE("every recorded trainer command parses into its typed value", "[unit][monitor]") {
  const auto sent = recorded_trainer_commands();
  REQUIRE(sent.size() == 17);
  for (const auto& s : sent) {
    CAPTURE(s);
    REQUIRE(parse_trainer_commands(s).ok());
  }
  auto move = parse_trainer_commands(sent[0]).value();
  const auto& a = std::get<AgentCommand>(move.at(0));
  CHECK(a.unum == 1);
  CHECK(a.team == Side::left);
  REQUIRE(a.move);
  CHECK(a.move->pos == Vec3{-5.0, 0.0, 0.4});
  CHECK(a.move->yaw == 0.0);
  CHECK_FALSE(a.pos);

  auto pos = std::get<AgentCommand>(parse_trainer_commands(sent[1]).value().at(0));  // no spaces between items
  CHECK(*pos.pos == Vec3{-6.0, 1.0, 0.4});
  auto turn = std::get<AgentCommand>(parse_trainer_commands(sent[2]).value().at(0));
  CHECK(turn.move->yaw == Approx(-std::numbers::pi / 2));  // -90 degrees faces +x

  CHECK(std::get<BallCommand>(parse_trainer_commands(sent[3]).value().at(0)).pos == Vec3{0.0, 0.0, 0.1});
  CHECK(std::get<PlayModeCommand>(parse_trainer_commands(sent[4]).value().at(0)).mode == "PlayOn");
  auto ball = std::get<BallCommand>(parse_trainer_commands(sent[6]).value().at(0));
  CHECK(*ball.pos == Vec3{1.0, 1.0, 0.042});
  CHECK(*ball.vel == Vec3{1.0, 0.0, 0.0});
  CHECK(std::get<KickOffCommand>(parse_trainer_commands(sent[8]).value().at(0)).team == Side::left);
  CHECK(std::get<SetTimeCommand>(parse_trainer_commands(sent[9]).value().at(0)).time == 100.0);
  CHECK(std::get<ScoreCommand>(parse_trainer_commands(sent[10]).value().at(0)) == ScoreCommand{1, 2});
  CHECK(std::holds_alternative<ReqFullStateCommand>(parse_trainer_commands(sent[11]).value().at(0)));
  CHECK(print_sexp(std::get<UnknownTrainerCommand>(parse_trainer_commands(sent[12]).value().at(0)).tree) == "(getAck)");
  CHECK(print_sexp(std::get<UnknownTrainerCommand>(parse_trainer_commands(sent[13]).value().at(0)).tree) ==
        "(select (unum 1) (team Left))");
  CHECK(std::holds_alternative<DropBallCommand>(parse_trainer_commands(sent[15]).value().at(0)));
  CHECK(std::holds_alternative<KillSimCommand>(parse_trainer_commands(sent[16]).value().at(0)));
}

TEST_CASE("trainer commands format as the monitor port accepts them", "[unit][monitor]") {
  const auto sent = recorded_trainer_commands();
  // the recording's spaced form comes out byte for byte
  for (std::size_t i : {0u, 3u, 4u, 5u, 7u, 8u, 9u, 10u, 11u, 12u, 15u, 16u}) {
    CAPTURE(sent[i]);
    CHECK(format_trainer_commands(parse_trainer_commands(sent[i]).value()) == sent[i]);
  }
  CHECK(format_trainer_commands(parse_trainer_commands(sent[1]).value()) == "(agent (unum 1) (team Left) (pos -6 1 0.4))");
  CHECK(format_trainer_commands(parse_trainer_commands(sent[6]).value()) == "(ball (pos 1 1 0.042) (vel 1 0 0))");
  const std::vector<TrainerCommand> cmds = {
      AgentCommand{2, Side::right, AgentMove{{1.5, -2.0, 0.35}, deg_to_rad(-90.0)}, std::nullopt, std::nullopt}, KickOffCommand{Side::right}};
  const std::string text = format_trainer_commands(cmds);
  CHECK(text == "(agent (unum 2) (team Right) (move 1.5 -2 0.35 -90))(kickOff Right)");
  CHECK(parse_trainer_commands(text).value() == cmds);
  CHECK_THROWS_AS(format_trainer_commands({PlayModeCommand{"Play On"}}), std::invalid_argument);

  // our reset extension: X Y ROT, ROT in degrees on the wire
  AgentCommand reset{3, Side::left, std::nullopt, std::nullopt, AgentReset{-10.0, 2.5, deg_to_rad(-90.0)}};
  const std::string rtext = format_trainer_commands({reset});
  CHECK(rtext == "(agent (unum 3) (team Left) (reset -10 2.5 -90))");
  CHECK(parse_trainer_commands(rtext).value() == std::vector<TrainerCommand>{reset});
}

TEST_CASE("bad trainer commands name the field", "[unit][monitor]") {
  const std::pair<const char*, const char*> cases[] = {
      {"(agent (unum 1) (team Middle) (pos 0 0 0))", "agent.team"},
      {"(agent (team Left) (pos 0 0 0))", "agent.unum"},
      {"(agent (unum 1) (team Left) (move 1 2 3))", "agent.move"},
      {"(agent (unum 1) (team Left) (reset 1 2))", "agent.reset"},
      {"(agent (unum 1) (team Left) (reset 1 2 x))", "agent.reset"},
      {"(agent (unum 1) (team Left) (pos 1 2 z))", "agent.pos"},
      {"(ball (spin 1 2 3))", "ball"},
      {"(ball (vel 1 2))", "ball.vel"},
      {"(kickOff Up)", "kickOff"},
      {"(playMode)", "playMode"},
      {"(score (left x))", "score.left"},
  };
  for (const auto& [text, field] : cases) {
    CAPTURE(text);
    auto r = parse_trainer_commands(text);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().field == field);
  }
}

TEST_CASE("the first monitor message: environment header and full scene graph", "[unit][monitor]") {
  const MonitorMessage m = monitor(1);
  const EnvironmentHeader& h = m.header;
  CHECK(*h.setting("FieldLength") == 30.0);
  CHECK(*h.setting("FieldWidth") == 20.0);
  CHECK(*h.setting("GoalWidth") == 2.1);
  CHECK(*h.setting("BallRadius") == 0.042);
  CHECK(*h.setting("RuleHalfTime") == 300.0);
  CHECK_FALSE(h.setting("Nope"));
  CHECK(h.settings.size() == 17);
  REQUIRE(h.play_modes.size() == 21);
  CHECK(h.play_modes[0] == "BeforeKickOff");
  CHECK(h.play_modes[3] == "PlayOn");
  CHECK(h.play_modes[20] == "pass_right");
  CHECK(*h.time == 0.0);
  CHECK(*h.half == 1);
  CHECK(*h.score_left == 0);
  CHECK(*h.play_mode == 0);
  CHECK_FALSE(h.team_left);
  CHECK(*monitor(4).header.team_left == "Probe");  // once the agent has sent init

  REQUIRE(m.scene);
  CHECK(m.scene->full);
  CHECK(m.scene->version_minor == 1);
  const SceneNode& light = m.scene->nodes.at(0);
  CHECK(light.kind == "TRF");
  CHECK((*light.transform)[12] == -10.0);
  CHECK((*light.transform)[14] == 10.0);
  CHECK(light.children.at(0).kind == "Light");
  CHECK(light.children.at(0).props.at(1) == SceneProperty{"setAmbient", {"0.8", "0.8", "0.8", "1"}});

  const auto poses = mesh_poses(*m.scene);
  const MeshPose* ball = find_mesh(poses, "models/soccerball.obj");
  REQUIRE(ball);
  CHECK(ball->world[12] == 0.0);
  CHECK(ball->world[14] == 0.0402764);
  CHECK(find_mesh(poses, "models/naobody0.obj") == nullptr);  // no robot yet
}

TEST_CASE("a trainer reads the robot's pose from the full graph and later updates", "[unit][monitor]") {
  // message 3: the robot has just been created at (0, -1, 1.5) and is falling
  const auto created = mesh_poses(*monitor(3).scene);
  const MeshPose* torso = find_mesh(created, "models/naobody0.obj");
  REQUIRE(torso);
  CHECK(torso->world[12] == Approx(0.0).margin(1e-12));
  CHECK(torso->world[13] == Approx(-1.0));
  CHECK(torso->world[14] == Approx(1.48823));

  // message 4 is the last full graph; message 5 (RDS) moves the torso to (-8, 1, 0.379)
  SceneGraph graph = *monitor(4).scene;
  const MonitorMessage update = monitor(5);
  CHECK_FALSE(update.scene->full);
  CHECK(update.scene->nodes.at(0).kind.empty());
  REQUIRE_FALSE(apply_scene_update(graph, *update.scene));
  const auto after = mesh_poses(graph);
  const MeshPose* moved = find_mesh(after, "models/naobody0.obj");
  REQUIRE(moved);
  CHECK(moved->world[12] == Approx(-8.00002));
  CHECK(moved->world[13] == Approx(1.0));
  CHECK(moved->world[14] == Approx(0.379336));
  // every later update applies to the same graph
  for (int seq = 6; seq <= 50; ++seq) {
    CAPTURE(seq);
    REQUIRE_FALSE(apply_scene_update(graph, *monitor(seq).scene));
  }
  // an update of another shape is refused, naming where
  SceneGraph small = *monitor(1).scene;
  auto e = apply_scene_update(small, *update.scene);
  REQUIRE(e);
  CHECK_THAT(e->reason, Catch::Contains("top-level nodes"));
}

TEST_CASE("formatting a parsed monitor message reproduces the recorded bytes", "[unit][monitor]") {
  // NOTE: exact for all 50 recorded messages: %g numbers read back and rewritten with %g are
  // the same text, and the node and property spacing follows the server's rules.
  for (const auto& r : read_transcript("monitor.txt", "S2M")) {
    INFO("monitor message " << r.seq);
    auto m = parse_monitor_message(r.message);
    REQUIRE(m.ok());
    CHECK(format_monitor_message(m.value()) == r.message);
  }
}

TEST_CASE("later headers carry only what changed", "[unit][monitor]") {
  auto m = parse_monitor_message("((time 100.44)(score_left 1)(score_right 2))(RDS 0 1)((nd))").value();
  CHECK(*m.header.time == 100.44);
  CHECK(*m.header.score_left == 1);
  CHECK_FALSE(m.header.play_mode);
  CHECK(m.header.play_modes.empty());
  CHECK(format_monitor_message(m) == "((time 100.44)(score_left 1)(score_right 2))(RDS 0 1)((nd))");
  CHECK(Transform(multiply(*monitor(1).scene->nodes[0].transform, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}))[12] ==
        -9.0);
}

TEST_CASE("bad monitor messages are errors naming the field", "[unit][monitor]") {
  const std::pair<const char*, const char*> cases[] = {
      {"((time x))", "header.time"},
      {"((half 1.5))", "header.half"},
      {"((time 0))(XYZ 0 1)(())", "scene"},
      {"((time 0))(RDS 0 1)", "scene"},
      {"((time 0))(RDS 0 1)((nd (SLT 1 2 3)))", "scene.nd[0].SLT"},
      {"((time 0))(RDS 0 1)((nd)(nd (nd ((a)))))", "scene.nd[1.0]"},
      {"((time 0))(RDS 0 1)((nd)(nd (nd x y)))", "scene.nd[1.0]"},
      {"((time 0))(RDS 0 1)((xx))", "scene.nd[0]"},
      {"", "header"},
  };
  for (const auto& [text, field] : cases) {
    CAPTURE(text);
    auto r = parse_monitor_message(text);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().field == field);
  }
}
