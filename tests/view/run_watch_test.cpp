// Reading a run folder as it grows, and the frames the browser gets from it and from a scene.
#include "view/run_watch.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "view/frames.hpp"

using namespace gs;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gs-view-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "logs");
  return dir;
}

void append(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::app | std::ios::binary);
  out << text;
}

// a history line as gaitswarm-master writes it for a walk run (values in F, maximised)
std::string walk_line(int round, long evaluations, double gbest_F, double l0_F, double l1_F) {
  json h = {{"round", round},
            {"iteration", round * 5},
            {"evaluations", evaluations},
            {"quantity", "F"},
            {"sense", "maximised"},
            {"gbest_fitness", gbest_F},
            {"gbest_F", gbest_F},
            {"lbest_fitness", {l0_F, l1_F}},
            {"seconds", 1.5 * round},
            {"stop", nullptr}};
  return h.dump() + "\n";
}

}  // namespace

TEST_CASE("RunWatcher follows history.jsonl line by line, and starts over when it shrinks", "[unit]") {
  const fs::path dir = fresh_dir("history");
  view::RunWatcher w(dir);
  CHECK(!w.poll());  // nothing there yet
  CHECK(w.state().rounds.empty());

  append(dir / "history.jsonl", walk_line(1, 40, 10.5, 10.5, 8.0));
  // half of the second line: only whole lines count
  const std::string second = walk_line(2, 80, 12.25, 11.0, 12.25);
  append(dir / "history.jsonl", second.substr(0, 30));
  REQUIRE(w.poll());
  REQUIRE(w.state().rounds.size() == 1);
  CHECK(w.state().walk);
  CHECK(w.state().swarms == 2);
  CHECK(w.state().rounds[0].evaluations == 40);
  CHECK(*w.state().rounds[0].gbest == 10.5);
  // lbests are shown as F, as the history holds them
  CHECK(*w.state().rounds[0].lbest[0] == 10.5);
  CHECK(*w.state().rounds[0].lbest[1] == 8.0);

  append(dir / "history.jsonl", second.substr(30) + "not json\n");
  REQUIRE(w.poll());
  REQUIRE(w.state().rounds.size() == 2);
  CHECK(*w.state().rounds[1].gbest == 12.25);
  CHECK(w.state().rounds[1].seconds == 3.0);
  CHECK(w.state().bad_lines == 1);
  CHECK(!w.restarted());
  CHECK(!w.poll());  // nothing new

  // a new run truncates the file
  { std::ofstream(dir / "history.jsonl", std::ios::trunc) << walk_line(1, 40, 3.0, 3.0, 2.0); }
  REQUIRE(w.poll());
  CHECK(w.restarted());
  REQUIRE(w.state().rounds.size() == 1);
  CHECK(*w.state().rounds[0].gbest == 3.0);
  fs::remove_all(dir);
}

TEST_CASE("RunWatcher: a benchmark run keeps the core's minimised values", "[unit]") {
  const fs::path dir = fresh_dir("bench");
  append(dir / "history.jsonl",
         json({{"round", 1}, {"evaluations", 400}, {"gbest_fitness", 12.5}, {"lbest_fitness", {12.5, nullptr}},
               {"stop", "evaluations"}})
                 .dump() +
             "\n");
  view::RunWatcher w(dir);
  REQUIRE(w.poll());
  CHECK(!w.state().walk);
  CHECK(*w.state().rounds[0].gbest == 12.5);
  CHECK(*w.state().rounds[0].lbest[0] == 12.5);
  CHECK(!w.state().rounds[0].lbest[1].has_value());  // that swarm did not report
  CHECK(w.state().stop == "evaluations");
  fs::remove_all(dir);
}

TEST_CASE("RunWatcher: results/walk_fast of format version 1 shows F as its panel does, a newer line is refused", "[unit]") {
  // rounds 1-3 and 134 of results/walk_fast/history.jsonl and its best.json: the core's -F in the
  // history (the view showed gBest -9.3207 while the panel said F 9.3207)
  const fs::path dir = fresh_dir("version1");
  fs::copy_file(std::string(GS_TEST_DATA_DIR) + "/formats/history_v1_walk.jsonl", dir / "history.jsonl");
  fs::copy_file(std::string(GS_TEST_DATA_DIR) + "/formats/best_v1_walk.json", dir / "best.json");
  view::RunWatcher w(dir);
  REQUIRE(w.poll());
  const auto& s = w.state();
  CHECK(s.walk);
  REQUIRE(s.rounds.size() == 4);
  CHECK(*s.rounds[0].gbest == -1.3536263748002735);
  CHECK(*s.rounds[0].lbest[0] == -5.470345416993301);
  CHECK(*s.rounds[1].gbest == 5.154991077331481);
  CHECK(*s.rounds[3].gbest == 9.320728058240853);
  REQUIRE(s.best.has_value());
  CHECK(*s.best->fitness == *s.rounds[3].gbest);
  CHECK(!s.refused);

  // a line a newer master wrote: not shown, and said why
  append(dir / "history.jsonl", R"({"format": {"name": "gaitswarm.history", "version": 4}, "round": 135})" "\n");
  w.poll();
  CHECK(s.rounds.size() == 4);
  REQUIRE(s.refused.has_value());
  CHECK_THAT(*s.refused, Catch::Contains((dir / "history.jsonl").string() + " round 135: gaitswarm.history version 4 is newer") &&
                             Catch::Contains("versions 1-3"));
  fs::remove_all(dir);
}

TEST_CASE("RunWatcher: best.json and the clients' logs name each robot's particle and the best gait's speed", "[unit]") {
  const fs::path dir = fresh_dir("logs");
  append(dir / "history.jsonl", walk_line(1, 8, 14.123456789, 14.123456789, 9.0));
  // lines as gaitswarm-agent client logs them (spdlog's pattern of common/log.cpp)
  append(dir / "logs" / "client-0-1.log",
         "2026-01-01 10:00:00.000 info  [client] client 0/1 joined\n"
         "2026-01-01 10:00:10.000 info  [client] trial 1 as robot left 2: F 9, speed 0.0500 m/s, walked 10.00 s\n"
         "2026-01-01 10:00:20.000 info  [client] trial 2 as robot left 2: F 14.1234568, speed 0.2100 m/s, walked 10.00 s\n");
  append(dir / "logs" / "client-1-0.log",
         "2026-01-01 10:00:00.000 info  [client] client 1/0 joined\n"
         "2026-01-01 10:00:10.000 info  [client] trial 1 as robot left 5: F -3, speed 0.0100 m/s, walked 4.20 s, fell\n");
  append(dir / "logs" / "master.log", "2026-01-01 10:00:00.000 info  [master] trial 1 as robot left 9: F 1\n");
  append(dir / "best.json",
         json({{"objective", "walk_forward"}, {"names", {"Ds", "Ts"}}, {"position", {0.08, 0.2}}, {"round", 1},
               {"evaluations", 8}, {"fitness", 14.123456789}, {"quantity", "F"}, {"sense", "maximised"}, {"gait", {{"Ds", 0.08}}}})
             .dump());
  view::RunWatcher w(dir);
  REQUIRE(w.poll());
  const auto& s = w.state();
  REQUIRE(s.particles.size() == 2);  // master.log is not a client's
  const view::ParticleStatus* p = w.particle_of("left", 2);
  REQUIRE(p != nullptr);
  CHECK(p->swarm == 0);
  CHECK(p->client == 1);
  CHECK(p->trials == 2);
  CHECK(*p->F == 14.1234568);
  CHECK(*p->speed == 0.21);
  CHECK(!p->fell);
  const view::ParticleStatus* q = w.particle_of("left", 5);
  REQUIRE(q != nullptr);
  CHECK(q->swarm == 1);
  CHECK(q->fell);
  CHECK(w.particle_of("right", 2) == nullptr);
  CHECK(w.particle_of("left", 9) == nullptr);

  REQUIRE(s.best.has_value());
  CHECK(s.best->names == std::vector<std::string>{"Ds", "Ts"});
  CHECK(s.best->position == std::vector<double>{0.08, 0.2});
  CHECK(*s.best->fitness == 14.123456789);
  // the trial whose F (9 digits in the log) is the best's: its speed is the best gait's speed
  REQUIRE(s.best->speed.has_value());
  CHECK(*s.best->speed == 0.21);
  fs::remove_all(dir);
}

TEST_CASE("run frames carry only the rows the browser has not had, unless reset", "[unit]") {
  view::RunState run;
  run.walk = true;
  run.swarms = 2;
  for (int i = 1; i <= 3; ++i) run.rounds.push_back({i, 10L * i, 1.0 * i, {1.0 * i, std::nullopt}, 2.0 * i});
  const json later = json::parse(view::run_frame(run, "/runs/x", 2, false));
  CHECK(later["type"] == "run");
  CHECK(later["reset"] == false);
  REQUIRE(later["rows"].size() == 1);
  CHECK(later["rows"][0][0] == 30);  // evaluations
  CHECK(later["rows"][0][1] == 3.0); // gbest
  CHECK(later["rows"][0][2][1].is_null());
  CHECK(later["rows"][0][3] == 3);   // round
  CHECK(later["best"].is_null());
  const json all = json::parse(view::run_frame(run, "/runs/x", 2, true));
  CHECK(all["rows"].size() == 3);
}

TEST_CASE("scene frames: poses to 0.1 mm, particles on the robots they drive", "[unit]") {
  view::SceneView s;
  s.time = 1.23456;
  s.play_mode = "PlayOn";
  s.team_left = "gaitswarm";
  s.ball = std::array<double, 3>{1.0, -2.0, 0.042};
  view::RobotView r;
  r.side = "left";
  r.team = "gaitswarm";
  r.unum = 4;
  r.bodies.push_back({"torso", {-10.000049, 0.5, 0.38}, {0.0, 0.0, -0.7071068, 0.7071068}});
  s.robots.push_back(r);
  view::ParticleStatus p;
  p.swarm = 1;
  p.client = 2;
  p.trials = 3;
  p.F = 11.5;
  p.speed = 0.2;
  const std::string text = view::scene_frame(s, 7, [&](const std::string& side, int unum) {
    return side == "left" && unum == 4 ? &p : nullptr;
  });
  const json f = json::parse(text);
  CHECK(f["type"] == "scene");
  CHECK(f["seq"] == 7);
  CHECK(f["time"] == 1.235);
  CHECK(f["teams"][0] == "gaitswarm");
  CHECK(f["field"]["length"] == 30);
  CHECK(f["ball"][1] == -2.0);
  REQUIRE(f["robots"].size() == 1);
  const json& body = f["robots"][0]["bodies"][0];
  CHECK(body[0] == "torso");
  CHECK(body[1] == -10.0);  // -10.000049 to 4 decimals
  CHECK(body[6] == -0.70711);
  CHECK(f["robots"][0]["particle"]["swarm"] == 1);
  CHECK(f["robots"][0]["particle"]["F"] == 11.5);
  // no lookup: no particle
  CHECK(!json::parse(view::scene_frame(s, 8))["robots"][0].contains("particle"));
}

TEST_CASE("the hello frame carries every robot type's body shapes", "[unit]") {
  const json h = json::parse(view::hello_frame(model::nao_models(), {"127.0.0.1:3200", ""}));
  CHECK(h["type"] == "hello");
  CHECK(h["run"].is_null());
  const auto& torso = model::nao_models().type(0).bodies[0];
  REQUIRE(torso.name == "torso");
  CHECK(h["models"]["0"]["torso"]["shape"] == "box");
  CHECK(h["models"]["0"]["torso"]["size"][2] == torso.size.z());
  CHECK(h["models"]["0"]["head"]["shape"] == "sphere");
  CHECK(h["models"]["0"]["neck"]["shape"] == "capsule");
  CHECK(h["models"]["4"].contains("ltoe"));
  CHECK(!h["models"]["0"].contains("ltoe"));
}
