#include "master/run_config.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "agent/walk/gait_params.hpp"
#include "common/swarm/benchmarks.hpp"

using gs::master::ConfigOverrides;
using gs::master::make_run_config;
using nlohmann::json;

TEST_CASE("the example configs read, and flags override the file", "[unit][cluster]") {
  const json file = gs::master::read_config_file(GS_CONFIGS_DIR "/rastrigin.json");
  auto rc = make_run_config(file, {});
  CHECK(rc.params.swarms == 2);
  CHECK(rc.params.particles == 4);
  CHECK(rc.params.max_iterations == 30);
  CHECK(rc.params.dimension() == 30);
  CHECK(rc.params.pc_formula == gs::swarm::PcFormula::code);
  CHECK(rc.params.refresh_gap == 5);
  CHECK_FALSE(rc.walk);
  CHECK(rc.wire.client_timeout_s == 30.0);
  ConfigOverrides o;
  o.swarms = 3;
  o.dim = 5;
  o.seed = 9;
  o.iterations = 7;
  rc = make_run_config(file, o);
  CHECK(rc.params.swarms == 3);
  CHECK(rc.params.dimension() == 5);
  CHECK(rc.params.seed == 9);
  CHECK(rc.params.max_iterations == 7);
  CHECK(rc.params.upper[0] == 5.12);
}

TEST_CASE("a walk config takes gait names with default bounds and resolves a gait file", "[unit][cluster]") {
  const auto dir = std::filesystem::temp_directory_path() / "gs-run-config-test";
  std::filesystem::create_directories(dir);
  // a previous run's best.json: the gait under "gait"
  json prev_gait = gs::walk::to_json(gs::walk::gait_preset("table2"));
  prev_gait["Ds"] = 0.0911;
  std::ofstream(dir / "best.json") << json{{"gait", prev_gait}, {"fitness", 3.0}}.dump();
  json file = gs::master::read_config_file(GS_CONFIGS_DIR "/walk_forward.json");
  file["objective_config"]["gait"] = "best.json";
  // the parameters of this test, whatever the shipped config optimizes: a0 takes the gait's bounds
  file["parameters"] = json::array({json{{"name", "Ds"}, {"lower", 0.04}, {"upper", 0.12}},
                                    json{{"name", "Hsw"}, {"lower", 0.01}, {"upper", 0.05}},
                                    json{{"name", "Ts"}, {"lower", 0.15}, {"upper", 0.35}},
                                    json{{"name", "Td"}, {"lower", 0.02}, {"upper", 0.1}}, json{{"name", "a0"}},
                                    json{{"name", "a1"}, {"lower", -0.2}, {"upper", 0.2}}});
  const auto rc = make_run_config(file, {}, dir.string());
  CHECK(rc.walk);
  REQUIRE(rc.params.names.size() == 6);
  CHECK(rc.params.names[4] == "a0");
  CHECK(rc.params.lower[4] == gs::walk::GaitParams::bounds("a0").min);
  CHECK(rc.params.upper[4] == gs::walk::GaitParams::bounds("a0").max);
  const json oc = json::parse(rc.wire.objective_config);
  REQUIRE(oc["gait"].is_object());
  CHECK(oc["gait"]["Ds"].get<double>() == 0.0911);
  CHECK(oc["trial"]["duration"] == 10);
  // the gait of a position: the base with the optimized values set
  const json g = gs::master::gait_json_at(rc.wire, {0.1, 0.02, 0.2, 0.05, 0.19, 0.0});
  CHECK(g["Ds"].get<double>() == 0.1);
  CHECK(g["Dw"] == prev_gait["Dw"]);
}

TEST_CASE("bad run configs name the key", "[unit][cluster]") {
  CHECK_THROWS_WITH(make_run_config(json{{"swarmz", 2}}, {}), Catch::Contains("swarmz: unknown key"));
  CHECK_THROWS_WITH(make_run_config(json{{"swarms", "two"}}, {}), Catch::Contains("swarms: wrong type"));
  CHECK_THROWS_WITH(make_run_config(json{{"objective", "walk_forward"}}, {}), Catch::Contains("parameters"));
  CHECK_THROWS_WITH(make_run_config(json{{"objective", "walk_forward"}, {"parameters", {{{"name", "Zz"}}}}}, {}),
                    Catch::Contains("parameters[0].name"));
  CHECK_THROWS_WITH(make_run_config(json{{"particles", 1}}, {}), Catch::Contains("particles = 1"));
  CHECK_THROWS_WITH(make_run_config(json{{"timeouts", {{"client_s", -1}}}}, {}), Catch::Contains("timeouts.client_s"));
}

TEST_CASE("a generational algorithm takes its settings in algorithm_config, checked with the key named", "[unit][cluster]") {
  const gs::master::RunConfig rc = make_run_config(
      json{{"algorithm", "cmaes"}, {"particles", 8}, {"algorithm_config", {{"sigma0", 0.25}, {"force_bounds", true}}}}, {});
  CHECK(rc.params.algorithm == gs::swarm::Algorithm::cmaes);
  CHECK(rc.wire.algorithm == "cmaes");
  CHECK(json::parse(rc.wire.algorithm_config) == json{{"sigma0", 0.25}, {"force_bounds", true}});
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "cma"}}, {}),
                    Catch::Contains("run config: algorithm: algorithm 'cma' is not one of"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "xnes"}, {"algorithm_config", {{"eta_mu", 2}}}}, {}),
                    Catch::Contains("algorithm_config.eta_mu = 2 is out of range"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "xnes"}, {"algorithm_config", 3}}, {}),
                    Catch::Contains("algorithm_config: expected an object"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "sade"}, {"variant", "code"}}, {}),
                    Catch::Contains("run config: variant: a setting of clpso and pso; sade takes its settings in algorithm_config"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "pso"}, {"algorithm_config", {{"omega", 0.5}}}}, {}),
                    Catch::Contains("pso takes no algorithm_config"));
}

TEST_CASE("a fixed-cost objective has its benchmark's ranges and keeps its name on the wire", "[unit][cluster]") {
  ConfigOverrides o;
  o.objective = "sleep:50ms";
  o.dim = 4;
  const auto rc = make_run_config(json::object(), o);
  CHECK(rc.wire.objective == "sleep:50ms");
  CHECK(rc.params.dimension() == 4);
  CHECK(rc.params.lower[0] == -100.0);  // sphere's Table II range
  CHECK(rc.params.upper[3] == 100.0);
  o.objective = "sleep:5ms:rastrigin";
  CHECK(make_run_config(json::object(), o).params.upper[0] == 5.12);
  o.objective = "sleep:5";
  CHECK_THROWS_WITH(make_run_config(json::object(), o), Catch::Matchers::Contains("no unit"));
}

TEST_CASE("a command config names and bounds every parameter, and the shipped ones read", "[unit][cluster]") {
  const json ok = json::parse(R"({"objective": "command", "parameters": [{"name": "step", "lower": 0, "upper": 2}],
    "objective_config": {"command": "agent --params {params} --out {out}", "sense": "minimised"}})");
  const auto rc = make_run_config(ok, {});
  CHECK(rc.params.names == std::vector<std::string>{"step"});
  CHECK(rc.params.upper == std::vector<double>{2.0});
  CHECK_FALSE(rc.walk);
  auto refused = [](const std::string& text) {
    try {
      (void)make_run_config(json::parse(text), {});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(refused(R"({"objective": "command", "parameters": [{"lower": 0, "upper": 1}], "objective_config": {"command": "a"}})"),
             Catch::Contains("parameters[0].name: missing"));
  CHECK_THAT(refused(R"({"objective": "command", "parameters": [{"name": "a", "upper": 1}], "objective_config": {"command": "a"}})"),
             Catch::Contains("parameters[0].lower: missing"));
  CHECK_THAT(refused(R"({"objective": "command", "objective_config": {"command": "a"}})"), Catch::Contains("parameters"));
  CHECK_THAT(refused(R"({"objective": "command", "parameters": [{"name": "a", "lower": 0, "upper": 1}], "objective_config": {}})"),
             Catch::Contains("objective_config.command: missing"));
  CHECK_THAT(refused(R"({"objective": "command", "parameters": [{"name": "a", "lower": 0, "upper": 1}],
                         "objective_config": {"command": "a {param}"}})"),
             Catch::Contains("objective_config.command: unknown placeholder {param}"));

  // the shipped examples (UT Austin Villa's need its folder in UTAV_DIR, here any folder)
  ::setenv("GAITSWARM_BIN", "/tmp", 0);
  ::setenv("UTAV_DIR", "/tmp", 0);
  for (const char* name : {"walk.json", "utav_walk.json", "utav_kick.json"}) {
    INFO(name);
    const auto c = make_run_config(gs::master::read_config_file(std::string(GS_CONFIGS_DIR "/command/") + name), {});
    CHECK(c.params.swarms == 2);
    CHECK(c.params.particles == 4);
    CHECK(c.params.dimension() >= 6);
  }
}
