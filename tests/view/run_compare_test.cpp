// Runs side by side: the config keys that differ, step curves merged onto one x axis, and run
// folders read as the compare frame shows them (an old history named, not drawn).
#include "view/run_compare.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace gs;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gs-compare-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// a walk config as experiment.sh keeps it (run_config.json)
json config(int seed, double ds_upper, int particles) {
  return {{"swarms", 2},
          {"particles", particles},
          {"seed", seed},
          {"algorithm", "clpso"},
          {"stop", {{"max_evaluations", 400}}},
          {"parameters", {{{"name", "Ds"}, {"lower", 0.09}, {"upper", ds_upper}},
                          {{"name", "Ts"}, {"lower", 0.11}, {"upper", 0.16}}}}};
}

void write_run(const fs::path& dir, const json& cfg, const std::vector<std::pair<long, double>>& rounds) {
  fs::create_directories(dir);
  std::ofstream(dir / "run_config.json") << cfg.dump(2);
  std::ofstream h(dir / "history.jsonl");
  int round = 0;
  for (const auto& [evaluations, F] : rounds) {
    ++round;
    h << json{{"round", round}, {"evaluations", evaluations}, {"quantity", "F"}, {"sense", "maximised"},
              {"gbest_fitness", F}, {"gbest_F", F}, {"lbest_fitness", {F}}, {"seconds", 30.0 * round}}
             .dump()
      << "\n";
  }
}

}  // namespace

TEST_CASE("a config flattens to keys, named parameters by their name", "[unit]") {
  const auto flat = view::flatten_config(config(1, 0.14, 4));
  CHECK(flat.at("seed") == 1);
  CHECK(flat.at("stop.max_evaluations") == 400);
  CHECK(flat.at("parameters.Ds.upper") == 0.14);
  CHECK(flat.at("parameters.Ts.lower") == 0.11);
  CHECK(flat.count("parameters.0.name") == 0);
  // a plain list keeps its indices
  const auto list = view::flatten_config(json{{"gait", {{"x", {1, 2}}}}});
  CHECK(list.at("gait.x.1") == 2);
}

TEST_CASE("config differences: only the keys whose values are not the same everywhere", "[unit]") {
  json a = config(1, 0.14, 4), b = config(2, 0.14, 4), c = config(2, 0.15, 4);
  c["algorithm_config"] = {{"sigma0", 0.3}};
  b["swarms"] = 2.0;  // the same number written otherwise
  // the parameters listed in another order are the same parameters
  std::swap(b["parameters"][0], b["parameters"][1]);
  const auto d = view::config_differences({a, b, c, std::nullopt});
  REQUIRE(d.size() == 3);
  CHECK(d[0].key == "algorithm_config.sigma0");
  CHECK(!d[0].values[0]);
  CHECK(!d[0].values[1]);
  CHECK(*d[0].values[2] == 0.3);
  CHECK(!d[0].values[3]);  // the run without a config
  CHECK(d[1].key == "parameters.Ds.upper");
  CHECK(*d[1].values[0] == 0.14);
  CHECK(*d[1].values[2] == 0.15);
  CHECK(d[2].key == "seed");
  CHECK(*d[2].values[0] == 1);
  CHECK(*d[2].values[1] == 2);
  // one config, or configs that are the same: nothing differs
  CHECK(view::config_differences({a, a}).empty());
  CHECK(view::config_differences({a, std::nullopt}).empty());
}

TEST_CASE("curves merge onto the union of their x as step curves", "[unit]") {
  // worked by hand: A holds 1 from 8, 3 from 16, 4 from 24; B 2 from 10, 5 from 20
  const view::Curve a = {{8, 1}, {16, 3}, {24, 4}}, b = {{10, 2}, {20, 5}};
  const auto m = view::merge_curves({a, b, {}});
  CHECK(m.x == std::vector<double>{8, 10, 16, 20, 24});
  const std::vector<std::optional<double>> ya = {1, 1, 3, 3, 4}, yb = {std::nullopt, 2, 2, 5, 5};
  CHECK(m.y[0] == ya);
  CHECK(m.y[1] == yb);
  CHECK(m.y[2] == std::vector<std::optional<double>>(5, std::nullopt));
  // every curve with points reached x = 20: A then held 3, B 5
  REQUIRE(m.common_x);
  CHECK(*m.common_x == 20);
  CHECK(m.at_common[0] == 3.0);
  CHECK(m.at_common[1] == 5.0);
  CHECK(!m.at_common[2]);
  CHECK(!view::merge_curves({{}, {}}).common_x);
}

TEST_CASE("two runs and a run of an unknown format version in one compare frame", "[unit]") {
  const fs::path dir = fresh_dir("frame");
  write_run(dir / "exp1" / "runs" / "pclpso-s1", config(1, 0.14, 4), {{8, 4.0}, {16, 5.0}, {24, 6.0}});
  write_run(dir / "exp1b" / "runs" / "pclpso-s1", config(1, 0.14, 8), {{16, 4.5}, {32, 5.5}});
  // a history of a format version this view does not know (a newer gaitswarm's)
  const fs::path old = dir / "walk_fast";
  fs::create_directories(old);
  std::ofstream(old / "history.jsonl")
      << R"({"format":{"name":"gaitswarm.history","version":99},"round":1,"evaluations":12,"gbest_fitness":1.35,"seconds":30})"
      << "\n";
  view::RunCompare compare({dir / "exp1" / "runs" / "pclpso-s1", dir / "exp1b" / "runs" / "pclpso-s1", old});
  REQUIRE(compare.poll());
  const json f = json::parse(compare.frame());
  REQUIRE(f["runs"].size() == 3);
  // the same folder name in two experiments: labelled by the experiment too
  CHECK(f["runs"][0]["label"] == "exp1/runs/pclpso-s1");
  CHECK(f["runs"][1]["label"] == "exp1b/runs/pclpso-s1");
  CHECK(f["runs"][0]["rows"].size() == 3);
  CHECK(f["runs"][0]["rows"][2] == json({24, 6.0, 90.0, 3}));
  CHECK(f["runs"][1]["rows"].size() == 2);
  CHECK(f["runs"][0]["problem"].is_null());
  CHECK(f["runs"][2]["rows"].empty());
  CHECK(f["runs"][2]["problem"].get<std::string>().find("version 99 is newer") != std::string::npos);
  CHECK(f["runs"][2]["config"] == "no run_config.json or input_config.json");
  // particles differ (4 and 8); the old run has no config and takes no part
  REQUIRE(f["differences"].size() == 1);
  CHECK(f["differences"][0]["key"] == "particles");
  CHECK(f["differences"][0]["values"] == json({4, 8, "—"}));
  // both reached 24 evaluations (the smaller final budget): the second run held 4.5 there, from 16 on
  CHECK(f["at_equal"]["evaluations"]["x"] == 24.0);
  CHECK(f["at_equal"]["evaluations"]["values"] == json({6.0, 4.5, nullptr}));
  CHECK(!compare.poll());
  fs::remove_all(dir);
}
