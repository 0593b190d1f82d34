// scripts/experiments/experiment.sh end to end: experiment 1 in its quick mode, cut to one seed and two
// iterations per arm (--seeds 1 --iterations 2) so it runs in about two minutes, into a temp
// folder. Checks what a user reads: the tables parse and agree with the runs' own histories,
// the two arms had the same budget (swarms x particles x iterations positions), every figure is
// a PNG with more than one colour in it, and the replayed speeds are physical.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using nlohmann::json;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("gs-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<json> history(const std::string& run) {
  std::vector<json> rows;
  std::istringstream in(read_text(run + "/history.jsonl"));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(json::parse(line));
  return rows;
}

}  // namespace

TEST_CASE("experiment 1 --quick writes tables, figures and runs with equal budgets", "[e2e][experiment]") {
  const std::string dir = fresh_dir("experiment1");
  const int rc = shell("BUILD_DIR=" GS_BUILD_DIR " " GS_EXPERIMENT_SCRIPT " 1 --quick --seeds 1 --iterations 2 --out " +
                       dir + " > " + dir + "/script.log 2>&1");
  const std::string log = read_text(dir + "/script.log");
  INFO(log);
  REQUIRE(rc == 0);
  CHECK(log.find("exp1 pso seed 1: done") != std::string::npos);
  CHECK(log.find("exp1 pclpso seed 1: done") != std::string::npos);

  // the per-run table: one row per arm, its numbers those of the run's own history
  const json runs = json::parse(read_text(dir + "/table-runs.json"));
  REQUIRE(runs.size() == 2);
  for (const auto& r : runs) {
    INFO(r.dump());
    const auto h = history(dir + "/" + r["run"].get<std::string>());
    REQUIRE(h.size() >= 1);
    CHECK(r["positions"] == h.back()["positions"]);
    CHECK(r["evaluations"] == h.back()["evaluations"]);
    CHECK(r["gbest_F"].get<double>() == Approx(h.back()["gbest_fitness"].get<double>()));
    CHECK(h.back()["sense"] == "maximised");
    // 8 particles x (the initial one + 2 iterations) = 24 positions; out-of-range ones are
    // counted, not evaluated
    CHECK(h.back()["positions"].get<int>() == 24);
    CHECK(h.back()["evaluations"].get<int>() + h.back()["out_of_range"].get<int>() == 24);
    // a replayed best gait walks at a speed a NAO can walk (or falls and scores 0)
    CHECK(r["replay_speed"].get<double>() >= 0.0);
    CHECK(r["replay_speed"].get<double>() < 1.5);
    CHECK(std::filesystem::exists(dir + "/" + r["run"].get<std::string>() + "/best.json"));
    CHECK_FALSE(std::filesystem::exists(dir + "/" + r["run"].get<std::string>() + "/logs"));
  }
  CHECK(runs[0]["arm"] != runs[1]["arm"]);
  CHECK(runs[0]["positions"] == runs[1]["positions"]);

  // the summary table in its three forms, with the paper's speeds beside ours
  const json speeds = json::parse(read_text(dir + "/table-speeds.json"));
  REQUIRE(speeds.size() == 2);
  for (const auto& s : speeds) CHECK((s["paper_speed"] == 0.56 || s["paper_speed"] == 0.65));
  CHECK(read_text(dir + "/table-speeds.csv").find("speed_best") != std::string::npos);
  CHECK(read_text(dir + "/table-speeds.md").find("| pclpso |") != std::string::npos);

  // every figure: a PNG that is not blank (more than a few distinct colours)
  for (const char* png : {"fig4-convergence.png", "fig5-xf.png", "fig6-swing-z.png", "fig7-swing-x.png"}) {
    INFO(png);
    const std::string path = dir + "/" + png;
    REQUIRE(std::filesystem::exists(path));
    CHECK(read_text(path).substr(1, 3) == "PNG");
    const int colours = shell("/usr/bin/python3 -c \"import sys, matplotlib.image as m; a = m.imread(sys.argv[1]); "
                              "n = len({tuple(p) for p in a.reshape(-1, a.shape[-1])}); sys.exit(min(n, 200))\" " + path);
    CHECK(colours > 5);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("experiment 3 --quick: three layers chained, Table 3 and the turning paths", "[e2e][experiment]") {
  // from the walk config's own gait (an empty results folder: no earlier experiment to build on),
  // one iteration per layer
  const std::string dir = fresh_dir("experiment3");
  const std::string empty = fresh_dir("experiment3-results");
  const int rc = shell("BUILD_DIR=" GS_BUILD_DIR " " GS_EXPERIMENT_SCRIPT " 3 --quick --iterations 1 --results " + empty +
                       " --out " + dir + " > " + dir + "/script.log 2>&1");
  const std::string log = read_text(dir + "/script.log");
  INFO(log);
  REQUIRE(rc == 0);

  // the layers, in order, each a run of its own with 8 particles x (the initial one + 1 iteration)
  const json layers = json::parse(read_text(dir + "/table-layers.json"));
  REQUIRE(layers.size() == 3);
  const std::vector<std::string> names{"lateral", "turn", "targets"};
  for (std::size_t i = 0; i < layers.size(); ++i) {
    INFO(layers[i].dump());
    CHECK(layers[i]["layer"] == names[i]);
    const std::string run = dir + "/" + layers[i]["run"].get<std::string>();
    const auto h = history(run);
    REQUIRE_FALSE(h.empty());
    CHECK(layers[i]["positions"] == h.back()["positions"]);
    CHECK(h.back()["positions"].get<int>() == 16);
    CHECK(layers[i]["gbest_F"].get<double>() == Approx(h.back()["gbest_fitness"].get<double>()));
    CHECK(std::filesystem::exists(run + "/best.json"));
  }
  // each layer starts from the one before: the later layers' base gait is the earlier's best
  const json turn_config = json::parse(read_text(dir + "/runs/layer-turn/run_config.json"));
  const json lateral_best = json::parse(read_text(dir + "/runs/layer-lateral/best.json"));
  CHECK(turn_config["objective_config"]["gait"]["Ds"] == lateral_best["gait"]["Ds"]);

  // Table 3: the four angles of the paper, beside its times; a walk that reached has a time and a
  // speed of 15 m over it, one that did not has neither
  const json table = json::parse(read_text(dir + "/table3.json"));
  REQUIRE(table.size() == 4);
  const std::vector<int> angles{30, 45, 60, 90};
  const std::vector<double> paper{21.27, 21.45, 21.78, 22.42};
  for (std::size_t i = 0; i < table.size(); ++i) {
    const json& r = table[i];
    INFO(r.dump());
    CHECK(r["angle_deg"] == angles[i]);
    CHECK(r["paper_time_s"].get<double>() == Approx(paper[i]));
    CHECK(r["distance_m"].get<double>() == Approx(15.0));
    if (r["reached"].get<bool>()) {
      CHECK(r["speed"].get<double>() == Approx(15.0 / r["time_s"].get<double>()).epsilon(0.02));
      CHECK(r["to_go_m"].get<double>() < 0.5);
    } else {
      CHECK(r["time_s"].is_null());
      CHECK(r["speed"].is_null());
    }
    const std::string path_csv = read_text(dir + "/turning-" + std::to_string(angles[i]) + ".csv");
    CHECK(path_csv.rfind("t,x,y,heading_deg,distance,forward,lateral,turn_deg", 0) == 0);
    CHECK(std::count(path_csv.begin(), path_csv.end(), '\n') > 5);
  }
  CHECK(read_text(dir + "/table3.md").find("| 90 |") != std::string::npos);
  CHECK(read_text(dir + "/fig-turning-paths.png").substr(1, 3) == "PNG");
  const json meta = json::parse(read_text(dir + "/meta.json"));
  CHECK(meta["experiment"] == 3);
  CHECK(meta["quick"] == true);
  CHECK(meta["base_gait_from"] == "walk config");
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(empty);
}
