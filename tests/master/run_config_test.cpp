#include "master/run_config.hpp"
#include "common/swarm/particle.hpp"

#include "master/cli_in_process.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "agent/walk/gait_params.hpp"
#include "common/swarm/benchmarks.hpp"

using gs::master::make_run_config;
using nlohmann::json;

namespace {

// the run-setting flags of gaitswarm-master's command line, parsed
boost::program_options::variables_map flags(std::vector<std::string> args) {
  namespace po = boost::program_options;
  po::options_description all;
  all.add_options()("config", po::value<std::string>(), "");
  all.add(gs::master::in_process_options());
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(all).run(), vm);
  po::notify(vm);
  return vm;
}

}  // namespace

TEST_CASE("the example configs read, and flags override the file", "[unit][cluster]") {
  const json file = gs::master::read_config_file(GS_CONFIGS_DIR "/rastrigin.json");
  auto rc = make_run_config(file);
  CHECK(rc.wire.swarm.swarms == 2);
  CHECK(rc.wire.swarm.particles == 4);
  CHECK(rc.wire.swarm.max_iterations == 30);
  CHECK(rc.wire.swarm.dimension() == 30);
  CHECK(rc.wire.swarm.pc_formula == gs::swarm::PcFormula::code);
  CHECK(rc.wire.swarm.refresh_gap == 5);
  CHECK_FALSE(rc.walk);
  CHECK(rc.wire.client_timeout_s == 30.0);
  rc = make_run_config(gs::master::config_with_flags(
      file, flags({"--swarms", "3", "--dim", "5", "--seed", "9", "--iterations", "7", "--evaluations", "900",
                   "--no-adopt-migrant", "--c2", "0.5"})));
  CHECK(rc.wire.swarm.swarms == 3);
  CHECK(rc.wire.swarm.particles == 4);  // the file's: not given
  CHECK(rc.wire.swarm.dimension() == 5);
  CHECK(rc.wire.swarm.seed == 9);
  CHECK(rc.wire.swarm.max_iterations == 7);
  CHECK(rc.wire.swarm.max_evaluations == 900);
  CHECK_FALSE(rc.wire.swarm.adopt_migrant);
  CHECK(rc.wire.swarm.c2 == 0.5);
  CHECK(rc.wire.swarm.upper[0] == 5.12);
  CHECK_FALSE(rc.wire.wall_seconds.has_value());
  // a wall-time budget over the file's (scripts/run.sh's few minutes of the fast walk)
  const json fast = gs::master::read_config_file(GS_CONFIGS_DIR "/walk_fast.json");
  CHECK(make_run_config(fast).wire.wall_seconds == 1680.0);
  // the fast walk's moves out of the box are clamped onto it; the in-process flag says the same
  CHECK(make_run_config(fast).wire.swarm.boundary == gs::swarm::Boundary::clamp);
  CHECK(rc.wire.swarm.boundary == gs::swarm::Boundary::skip);
  CHECK(make_run_config(gs::master::config_with_flags(file, flags({"--boundary", "clamp"}))).wire.swarm.boundary ==
        gs::swarm::Boundary::clamp);
  CHECK(make_run_config(gs::master::config_with_flags(fast, flags({"--wall-seconds", "300"}))).wire.wall_seconds == 300.0);
  CHECK_THROWS_WITH(make_run_config(gs::master::config_with_flags(file, flags({"--wall-seconds", "-1"}))),
                    Catch::Contains("wall_seconds"));
  CHECK_THROWS_WITH(gs::master::config_with_flags(file, flags({"--algorithm", "sade", "--c1", "1"})),
                    Catch::Contains("--c1 is a setting of clpso and pso; sade takes its settings in --algorithm-config"));
  CHECK_THROWS_WITH(gs::master::config_with_flags(file, flags({"--algorithm-config", "[1]"})),
                    Catch::Contains("--algorithm-config: expected a JSON object"));
}

TEST_CASE("one set of defaults: an empty config is CLPSO as the released code has it, in either mode", "[unit][cluster]") {
  // the released CLPSO code's settings (Liang et al. 2006; docs/optimizers.md), one swarm of 40
  const gs::swarm::Params& p = make_run_config(json::object()).wire.swarm;
  CHECK(p.algorithm == gs::swarm::Algorithm::clpso);
  CHECK(p.swarms == 1);
  CHECK(p.particles == 40);
  CHECK(p.migration_period == 10);
  CHECK(p.refresh_gap == 5);
  CHECK_FALSE(p.reset_on_improvement);
  CHECK(p.w0 == 0.9);
  CHECK(p.w1 == 0.2);
  CHECK(p.c1 == 1.49445);
  CHECK(p.c2 == 0.0);
  CHECK(p.vmax_fraction == 0.2);
  CHECK(p.pc_formula == gs::swarm::PcFormula::code);
  CHECK(p.seed == 1);
  CHECK(p.max_iterations == gs::master::kDefaultIterations);
  CHECK(p.max_evaluations == 0);
  CHECK(p.dimension() == 30);  // rastrigin, [-5.12, 5.12]
  CHECK(p.upper[29] == 5.12);
  // an evaluation budget alone sets no iteration limit
  const auto budget = make_run_config(json{{"stop", {{"max_evaluations", 5000}}}}).wire.swarm;
  CHECK(budget.max_iterations == 0);
  CHECK(budget.max_evaluations == 5000);
  // the in-process runner without a flag: the same struct, field for field
  CHECK(gs::master::read_in_process(flags({})).config.wire.swarm == p);
}

TEST_CASE("a config accepted by the in-process runner is accepted by the distributed run, and the other way", "[unit][cluster]") {
  const auto dir = std::filesystem::temp_directory_path() / "gs-run-config-modes";
  std::filesystem::create_directories(dir);
  const std::vector<json> configs = {
      gs::master::read_config_file(GS_CONFIGS_DIR "/rastrigin.json"),
      json::object(),
      json{{"algorithm", "pso"}, {"objective", "rot_ackley"}, {"dim", 10}, {"stop", {{"max_evaluations", 4000}}}},
      json{{"algorithm", "cmaes"}, {"algorithm_config", {{"sigma0", 0.3}}}, {"particles", 8}, {"objective", "sphere"}},
      json{{"variant", "paper"}, {"swarms", 3}, {"migration_period", 2}, {"objective", "griewank"}, {"dim", 4}},
      // refused by both
      json{{"particles", 1}},
      json{{"w0", 1.5}},
      json{{"algorithm", "sade"}, {"c1", 1.0}},
  };
  for (std::size_t i = 0; i < configs.size(); ++i) {
    CAPTURE(configs[i].dump());
    std::string file = "c";
    file += std::to_string(i);  // (not "c" + to_string: GCC 12's -Wrestrict misfires on it here)
    const std::string path = (dir / (file + ".json")).string();
    std::ofstream(path) << configs[i].dump();
    std::string distributed_error, in_process_error;
    std::optional<gs::master::RunConfig> distributed;
    std::optional<gs::master::InProcessOptions> in_process;
    try {
      distributed = gs::master::run_config_of(flags({"--config", path}));
    } catch (const std::invalid_argument& e) {
      distributed_error = e.what();
    }
    try {
      in_process = gs::master::read_in_process(flags({"--config", path}));
    } catch (const std::invalid_argument& e) {
      in_process_error = e.what();
    }
    CHECK(distributed_error == in_process_error);
    REQUIRE(distributed.has_value() == in_process.has_value());
    if (!distributed) continue;
    CHECK(distributed->wire == in_process->config.wire);
    // and what the clients get over the wire is that same struct
    const std::string text = gs::proto::to_json(gs::proto::ClusterMessage{gs::proto::kClusterProtocolVersion, "t", distributed->wire});
    auto back = gs::proto::parse_cluster_message(text);
    REQUIRE(back.ok());
    CHECK(std::get<gs::proto::Params>(back.value().body).swarm == in_process->config.wire.swarm);
  }
}

TEST_CASE("a walk config takes gait names with default bounds and resolves a gait file", "[unit][cluster]") {
  const auto dir = std::filesystem::temp_directory_path() / "gs-run-config-test";
  std::filesystem::create_directories(dir);
  // a previous run's best.json: the gait under "gait"
  json prev_gait = gs::agent::walk::to_json(gs::agent::walk::gait_preset("table2"));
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
  const auto rc = make_run_config(file, dir.string());
  CHECK(rc.walk);
  REQUIRE(rc.wire.swarm.names.size() == 6);
  CHECK(rc.wire.swarm.names[4] == "a0");
  CHECK(rc.wire.swarm.lower[4] == gs::agent::walk::GaitParams::bounds("a0").min);
  CHECK(rc.wire.swarm.upper[4] == gs::agent::walk::GaitParams::bounds("a0").max);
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
  CHECK_THROWS_WITH(make_run_config(json{{"swarmz", 2}}), Catch::Contains("swarmz: unknown key"));
  // run.sh's refine stage: a master accepts the object and runs one stage; anything else is named
  CHECK_NOTHROW(make_run_config(json{{"refine", {{"after", 0.45}, {"box", 0.3}, {"iterations", 150}}}}));
  CHECK_THROWS_WITH(make_run_config(json{{"refine", 0.3}}), Catch::Contains("refine: expected an object"));
  // run.sh's validation stage: its keys are scripts/lib/validate.py's to check
  CHECK_NOTHROW(make_run_config(json{{"validate", {{"candidates", 12}, {"trials", 30}}}}));
  CHECK_THROWS_WITH(make_run_config(json{{"validate", true}}), Catch::Contains("validate: expected an object"));
  CHECK_THROWS_WITH(make_run_config(json{{"swarms", "two"}}), Catch::Contains("swarms: wrong type"));
  CHECK_THROWS_WITH(make_run_config(json{{"objective", "walk_forward"}}), Catch::Contains("parameters"));
  CHECK_THROWS_WITH(make_run_config(json{{"objective", "walk_forward"}, {"parameters", {{{"name", "Zz"}}}}}),
                    Catch::Contains("parameters[0].name"));
  CHECK_THROWS_WITH(make_run_config(json{{"particles", 1}}), Catch::Contains("particles = 1"));
  CHECK_THROWS_WITH(make_run_config(json{{"boundary", "wrap"}}),
                    Catch::Contains("run config: boundary: boundary 'wrap' is not one of skip, clamp"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "cmaes"}, {"boundary", "clamp"}}),
                    Catch::Contains("boundary: a setting of clpso and pso"));
  CHECK_THROWS_WITH(make_run_config(json{{"timeouts", {{"client_s", -1}}}}), Catch::Contains("timeouts.client_s"));
}

TEST_CASE("a generational algorithm takes its settings in algorithm_config, checked with the key named", "[unit][cluster]") {
  const gs::master::RunConfig rc = make_run_config(
      json{{"algorithm", "cmaes"}, {"particles", 8}, {"algorithm_config", {{"sigma0", 0.25}, {"force_bounds", true}}}});
  CHECK(rc.wire.swarm.algorithm == gs::swarm::Algorithm::cmaes);
  CHECK(json::parse(rc.wire.swarm.algorithm_config) == json{{"sigma0", 0.25}, {"force_bounds", true}});
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "cma"}}),
                    Catch::Contains("run config: algorithm: algorithm 'cma' is not one of"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "xnes"}, {"algorithm_config", {{"eta_mu", 2}}}}),
                    Catch::Contains("algorithm_config.eta_mu = 2 is out of range"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "xnes"}, {"algorithm_config", 3}}),
                    Catch::Contains("algorithm_config: expected an object"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "sade"}, {"variant", "code"}}),
                    Catch::Contains("run config: variant: a setting of clpso and pso; sade takes its settings in algorithm_config"));
  CHECK_THROWS_WITH(make_run_config(json{{"algorithm", "pso"}, {"algorithm_config", {{"omega", 0.5}}}}),
                    Catch::Contains("pso takes no algorithm_config"));
}

TEST_CASE("a fixed-cost objective has its benchmark's ranges and keeps its name on the wire", "[unit][cluster]") {
  const auto rc = make_run_config(json{{"objective", "sleep:50ms"}, {"dim", 4}});
  CHECK(rc.wire.objective == "sleep:50ms");
  CHECK(rc.wire.swarm.dimension() == 4);
  CHECK(rc.wire.swarm.lower[0] == -100.0);  // sphere's Table II range
  CHECK(rc.wire.swarm.upper[3] == 100.0);
  CHECK(make_run_config(json{{"objective", "sleep:5ms:rastrigin"}}).wire.swarm.upper[0] == 5.12);
  CHECK_THROWS_WITH(make_run_config(json{{"objective", "sleep:5"}}), Catch::Matchers::Contains("no unit"));
}

TEST_CASE("a command config names and bounds every parameter, and the shipped ones read", "[unit][cluster]") {
  const json ok = json::parse(R"({"objective": "command", "parameters": [{"name": "step", "lower": 0, "upper": 2}],
    "objective_config": {"command": "agent --params {params} --out {out}", "sense": "minimised"}})");
  const auto rc = make_run_config(ok);
  CHECK(rc.wire.swarm.names == std::vector<std::string>{"step"});
  CHECK(rc.wire.swarm.upper == std::vector<double>{2.0});
  CHECK_FALSE(rc.walk);
  auto refused = [](const std::string& text) {
    try {
      (void)make_run_config(json::parse(text));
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

  // an initialisation range: where given, the first positions' range; elsewhere the bounds
  const auto init = make_run_config(json::parse(R"({"objective": "command", "objective_config": {"command": "a"},
    "parameters": [{"name": "a", "lower": 0, "upper": 2, "init_lower": 0.9, "init_upper": 1.1},
                   {"name": "b", "lower": -1, "upper": 1}]})"));
  CHECK(init.wire.swarm.init_lower == std::vector<double>{0.9, -1.0});
  CHECK(init.wire.swarm.init_upper == std::vector<double>{1.1, 1.0});
  CHECK(rc.wire.swarm.init_lower.empty());
  // and the particles start inside it (the first position of every particle of both swarms)
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < 4; ++j) {
      auto params = init.wire.swarm;
      params.swarms = 2;
      params.particles = 4;
      const gs::swarm::Particle particle(params, gs::swarm::ParticleId{s, j});
      CHECK(particle.position()[0] >= 0.9);
      CHECK(particle.position()[0] <= 1.1);
    }
  CHECK_THAT(refused(R"({"objective": "command", "objective_config": {"command": "a"},
                         "parameters": [{"name": "a", "lower": 0, "upper": 1, "init_upper": 1.5}]})"),
             Catch::Contains("init_upper"));

  // a start position (the refine stage's: the first stage's best), by name in any order or as a list
  const std::string two = R"("objective": "command", "objective_config": {"command": "a"},
    "parameters": [{"name": "a", "lower": 0, "upper": 2}, {"name": "b", "lower": -1, "upper": 1}])";
  CHECK(make_run_config(json::parse("{" + two + R"(, "start_position": {"b": -0.5, "a": 1.5}})")).wire.swarm.start_position ==
        std::vector<double>{1.5, -0.5});
  CHECK(make_run_config(json::parse("{" + two + R"(, "start_position": [0.25, 0.75]})")).wire.swarm.start_position ==
        std::vector<double>{0.25, 0.75});
  CHECK(make_run_config(json::parse("{" + two + "}")).wire.swarm.start_position.empty());
  CHECK_THAT(refused("{" + two + R"(, "start_position": {"a": 1}})"), Catch::Contains("start_position: lacks parameter 'b'"));
  CHECK_THAT(refused("{" + two + R"(, "start_position": {"a": 1, "b": 0, "c": 2}})"),
             Catch::Contains("start_position.c: not one of the run's parameters"));
  CHECK_THAT(refused("{" + two + R"(, "start_position": [1]})"), Catch::Contains("has 1 values for 2 dimensions"));
  CHECK_THAT(refused("{" + two + R"(, "start_position": {"a": 3, "b": 0}})"), Catch::Contains("start_position[0] = 3"));
  CHECK_THAT(refused("{" + two + R"(, "start_position": {"a": "x", "b": 0}})"), Catch::Contains("start_position.a: expected a number"));
  CHECK_THAT(refused(R"({"objective": "command", "objective_config": {"command": "a"},
                         "parameters": [{"name": "a", "lower": 0, "upper": 1, "init": 0.5}]})"),
             Catch::Contains("parameters[0].init: unknown key"));

  // the shipped examples (UT Austin Villa's need its folder in UTAV_DIR, here any folder)
  ::setenv("GAITSWARM_BIN", "/tmp", 0);
  ::setenv("UTAV_DIR", "/tmp", 0);
  for (const char* name : {"walk.json", "utav_walk.json", "utav_kick.json"}) {
    INFO(name);
    const auto c = make_run_config(gs::master::read_config_file(std::string(GS_CONFIGS_DIR "/command/") + name));
    CHECK(c.wire.swarm.swarms == 2);
    CHECK(c.wire.swarm.particles == 4);
    CHECK(c.wire.swarm.dimension() >= 6);
  }
}
