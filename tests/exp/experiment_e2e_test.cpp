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
#include <utility>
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

TEST_CASE("experiment 3 --quick: three walk-to-targets layers chained, Table 3 with repeats", "[e2e][experiment]") {
  // from the config's base gait (configs/gaits/omni.json; an empty results folder: no earlier
  // experiment is read), one iteration per layer, one turning-test walk per angle
  const std::string dir = fresh_dir("experiment3");
  const std::string empty = fresh_dir("experiment3-results");
  const int rc = shell("BUILD_DIR=" GS_BUILD_DIR " " GS_EXPERIMENT_SCRIPT " 3 --quick --iterations 1 --results " + empty +
                       " --out " + dir + " > " + dir + "/script.log 2>&1");
  const std::string log = read_text(dir + "/script.log");
  INFO(log);
  REQUIRE(rc == 0);

  // the layers, in order, each a run of its own with 8 particles x (the initial one + 1 iteration),
  // each walking to targets, each searching what the one before searched and more
  const json layers = json::parse(read_text(dir + "/table-layers.json"));
  REQUIRE(layers.size() == 3);
  const std::vector<std::string> names{"start", "curves", "stop"};
  const std::vector<int> searched{9, 11, 12};
  for (std::size_t i = 0; i < layers.size(); ++i) {
    INFO(layers[i].dump());
    CHECK(layers[i]["layer"] == names[i]);
    CHECK(layers[i]["objective"] == "walk_targets");
    CHECK(layers[i]["parameters"] == searched[i]);
    CHECK(layers[i]["walks"] == 4);
    const std::string run = dir + "/" + layers[i]["run"].get<std::string>();
    const auto h = history(run);
    REQUIRE_FALSE(h.empty());
    CHECK(layers[i]["positions"] == h.back()["positions"]);
    CHECK(h.back()["positions"].get<int>() == 16);
    CHECK(layers[i]["gbest_F"].get<double>() == Approx(h.back()["gbest_fitness"].get<double>()));
    CHECK(std::filesystem::exists(run + "/best.json"));
  }
  // each layer starts from the one before: its base gait is the earlier's best, and the inherited
  // parameters are searched in the layer's box (0.3 of the range) around it, the new ones whole
  const json curves = json::parse(read_text(dir + "/runs/layer-curves/run_config.json"));
  const json start_best = json::parse(read_text(dir + "/runs/layer-start/best.json"));
  const json stop = json::parse(read_text(dir + "/runs/layer-stop/run_config.json"));
  CHECK(curves["objective_config"]["gait"]["Ds"] == start_best["gait"]["Ds"]);
  CHECK(curves["objective_config"]["trial"]["targets"][0]["via"].size() == 1);
  CHECK(stop["objective_config"]["trial"]["stop_radius"].get<double>() == Approx(0.15));
  auto range = [](const json& config, const std::string& name) {
    for (const json& p : config["parameters"])
      if (p["name"] == name) return std::pair{p["lower"].get<double>(), p["upper"].get<double>()};
    FAIL("no parameter " << name);
    return std::pair{0.0, 0.0};
  };
  const auto [ds_lo, ds_hi] = range(curves, "Ds");
  CHECK(ds_hi - ds_lo == Approx(0.3 * (0.14 - 0.06)));
  CHECK(start_best["gait"]["Ds"].get<double>() >= ds_lo);
  CHECK(start_best["gait"]["Ds"].get<double>() <= ds_hi);
  CHECK(range(curves, "k_ankle_pitch") == std::pair{0.1, 0.35});
  CHECK(range(stop, "D_lat") == std::pair{0.01, 0.04});
  // the first layer searches in its box around the base gait's values, its own S_theta whole
  const json start = json::parse(read_text(dir + "/runs/layer-start/run_config.json"));
  const std::string script = GS_EXPERIMENT_SCRIPT;  // SOURCE/scripts/experiments/experiment.sh
  const std::string source = script.substr(0, script.rfind("/scripts/"));
  const json omni = json::parse(read_text(source + "/configs/gaits/omni.json"));
  const auto [start_lo, start_hi] = range(start, "Ds");
  CHECK(start_hi - start_lo == Approx(0.3 * (0.14 - 0.06)));
  CHECK(omni["gait"]["Ds"].get<double>() > start_lo);
  CHECK(omni["gait"]["Ds"].get<double>() < start_hi);
  CHECK(start["objective_config"]["gait"]["Ds"] == omni["gait"]["Ds"]);
  CHECK(range(start, "S_theta").second == Approx(15.0 * 3.14159265 / 180.0).epsilon(1e-4));

  // Table 3: the four angles of the paper, beside its times, one seeded walk each; a mean speed is
  // 15 m over the mean time of the walks that reached
  const json table = json::parse(read_text(dir + "/table3.json"));
  REQUIRE(table.size() == 4);
  const std::vector<int> angles{30, 45, 60, 90};
  const std::vector<double> paper{21.27, 21.45, 21.78, 22.42};
  for (std::size_t i = 0; i < table.size(); ++i) {
    const json& r = table[i];
    INFO(r.dump());
    CHECK(r["angle_deg"] == angles[i]);
    CHECK(r["paper_time_s"].get<double>() == Approx(paper[i]));
    CHECK(r["walks"] == 1);
    if (r["reached"].get<int>() == 1) {
      CHECK(r["mean_speed"].get<double>() == Approx(15.0 / r["mean_time_s"].get<double>()).epsilon(0.001));
    } else {
      CHECK(r["reached"] == 0);
      CHECK(r["mean_time_s"].is_null());
      CHECK(r["mean_speed"].is_null());
    }
  }
  // every walk's line, as turning-test.py writes it
  const std::string walks = read_text(dir + "/turning-layered/turning.jsonl");
  CHECK(std::count(walks.begin(), walks.end(), '\n') == 4);
  CHECK(read_text(dir + "/table3.md").find("| 90 | 1 |") != std::string::npos);
  CHECK(read_text(dir + "/fig-turning-paths.png").substr(1, 3) == "PNG");
  const json meta = json::parse(read_text(dir + "/meta.json"));
  CHECK(meta["experiment"] == 3);
  CHECK(meta["quick"] == true);
  CHECK(meta["turning_repeats"] == 1);
  CHECK(meta["base_gait_from"] == "configs/gaits/omni.json");
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(empty);
}
