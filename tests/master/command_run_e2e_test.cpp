// The command objective in a distributed run: master, swaps and clients as processes, each
// evaluation a fake agent (a shell command that reads the params file and reports a benchmark
// value, or fails in every way a real one can).
#include "master/master.hpp"
#include "master/run_config.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/swarm/benchmarks.hpp"
#include "common/swarm/runner.hpp"
#include "tests/common/cluster_process.hpp"

using gs::test::ClusterRun;
using nlohmann::json;

namespace {

// the sphere function of the params file's values, as awk computes it: the same doubles, in the
// same order, as the benchmark ({{ }} and $$ are the template's literal braces and dollars)
const std::string kSphere = R"(awk -F'\t' '{{s += $$2 * $$2}} END {{printf "%.17g\n", s}}' {params})";

// a run config of the command objective in `dim` dimensions over [-100, 100] (sphere's range)
std::string write_config(const std::string& dir, int dim, const json& objective_config) {
  json c;
  c["objective"] = "command";
  c["parameters"] = json::array();
  for (int d = 0; d < dim; ++d)
    c["parameters"].push_back({{"name", std::string("x") + std::to_string(d)}, {"lower", -100.0}, {"upper", 100.0}});
  c["objective_config"] = objective_config;
  const std::string path = dir + "/run.json";
  std::ofstream(path) << c.dump(2);
  return path;
}

ClusterRun command_run(const std::string& name, int dim, const json& objective_config) {
  ClusterRun c;
  c.dir = gs::test::fresh_dir(name);
  c.objective = "command";
  c.dim = dim;
  c.extra_master = {"--config", write_config(c.dir, dim, objective_config)};
  return c;
}

// the processes whose command line holds `marker`
int running_with(const std::string& marker) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = gs::test::read_text(e.path().string() + "/cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    std::string stat = gs::test::read_text(e.path().string() + "/stat");
    const auto close = stat.rfind(')');
    const bool zombie = close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z';
    if (!zombie && cmd.find(marker) != std::string::npos) ++n;
  }
  return n;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("a fake agent's benchmark value through the command objective: the in-process runner's result",
          "[e2e][cluster]") {
  auto c = command_run("command-sphere", 3, {{"command", kSphere + " > {out}"}, {"sense", "minimised"}});
  c.start_all();
  REQUIRE(c.wait_all(120.0) == 0);
  CHECK(c.logged_errors().empty());
  CHECK_THAT(c.all_logs(), !Catch::Contains("failed ("));

  // the same run in process on sphere, with the master's parameters (the command's bounds are
  // also its initial range): the values passed through text with every digit
  json file = gs::master::read_config_file(c.extra_master[1]);
  file["swarms"] = c.swarms;
  file["particles"] = c.particles;
  file["migration_period"] = c.period;
  file["iterations"] = c.iterations;
  file["seed"] = c.seed;
  const auto rc = gs::master::make_run_config(file);
  const auto bench = gs::swarm::make_benchmark("sphere", 3);
  const auto ref = gs::swarm::Runner(rc.wire.swarm, gs::swarm::serial_evaluator(bench.function)).run();
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  CHECK(best["quantity"] == "fitness");
  CHECK(best["sense"] == "minimised");
  CHECK(best["fitness"].get<double>() == ref.best.fitness);
  CHECK(best["position"].get<std::vector<double>>() == ref.best.position);
  CHECK(best["fitness"].get<double>() < 100.0);  // from ~1e4 at random starts towards the optimum 0
  const auto h = c.history();
  REQUIRE_FALSE(h.empty());
  CHECK(h.back()["failed_total"] == 0);
  CHECK(h.back()["evaluations"].get<std::int64_t>() == ref.evaluations);
}

TEST_CASE("failed evaluations are counted once each with their reason, the run completes, nothing is left running",
          "[e2e][cluster]") {
  // CLPSO (the clients' pbests) and CMA-ES (the swap's generations: a failure is the worst value)
  const std::string algorithm = GENERATE(std::string("clpso"), std::string("cmaes"));
  CAPTURE(algorithm);
  // by the evaluation's {seed}: exit 1, hang past the limit, garbage, NaN, or the value
  const std::string flaky = std::string(
                                "case $$(( {seed} % 5 )) in 0) exit 1;; 1) sleep 30.125;; 2) echo garbage > {out};; "
                                "3) echo nan > {out};; *) ") +
                            kSphere + " > {out};; esac";
  auto c = command_run("command-flaky-" + algorithm, 3, {{"command", flaky}, {"time_limit_s", 1.0}, {"sense", "minimised"}});
  if (algorithm != "clpso") {
    json config = gs::master::read_config_file(c.extra_master[1]);
    config["algorithm"] = algorithm;
    std::ofstream(c.extra_master[1]) << config.dump();
  }
  c.particles = algorithm == "clpso" ? 3 : 5;  // pagmo's CMA-ES wants a population of 5 or more
  c.period = 3;
  c.iterations = 8;
  c.start_all();
  REQUIRE(c.wait_all(180.0) == 0);
  CHECK(c.logged_errors().empty());

  // every failure in a client's log once, with its kind and reason; the history counts the same
  std::string clients;
  for (int s = 0; s < c.swarms; ++s)
    for (int j = 0; j < c.particles; ++j)
      clients += gs::test::read_text(c.dir + "/client" + std::to_string(s) + "-" + std::to_string(j) + ".log");
  const int failures = count(clients, "the evaluation failed");
  CHECK(failures > 0);
  CHECK(count(clients, "failed (exit)") > 0);
  CHECK(count(clients, "failed (timeout)") > 0);
  CHECK(count(clients, "failed (garbage)") > 0);
  CHECK(count(clients, "failed (not_finite)") > 0);
  CHECK_THAT(clients, Catch::Contains("exited with status 1") && Catch::Contains("time limit of 1 s"));
  const auto h = c.history();
  REQUIRE_FALSE(h.empty());
  std::int64_t per_round = 0;
  for (const auto& line : h) per_round += line["failed"].get<std::int64_t>();
  CHECK(per_round == failures);
  CHECK(h.back()["failed_total"] == failures);
  CHECK(h.back()["stop"] == "iterations");
  // the pbests stayed finite: some evaluations succeeded and a failure never replaced them
  CHECK(std::isfinite(h.back()["gbest_fitness"].get<double>()));
  // no hung command survives its evaluation or the run (a killed one may take a moment to go)
  int left = running_with("30.125");
  for (int i = 0; i < 50 && left > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    left = running_with("30.125");
  }
  CHECK(left == 0);
}

TEST_CASE("our walk through the command objective finds what the built-in walk objective finds", "[e2e][cluster]") {
  // the shipped configs, made short: 1 swarm of 2 particles, 3 rounds of 10 s trials
  ::setenv("GAITSWARM_BIN", GS_BUILD_DIR, 1);
  auto shorten = [](ClusterRun& c) {
    c.swarms = 1;
    c.particles = 2;
    c.period = 3;
    c.iterations = 2;
  };
  ClusterRun builtin;
  builtin.dir = gs::test::fresh_dir("command-walk-builtin");
  builtin.objective = "walk_forward";
  builtin.extra_master = {"--config", GS_CONFIGS_DIR "/walk_forward.json"};
  shorten(builtin);
  // its clients share one gaitswarm-sim, as scripts/run.sh starts it
  const std::string ports = builtin.dir + "/sim.port";
  // stopped when the case ends, also when a REQUIRE ends it early
  gs::test::Child sim({GS_SIM_EXE, "--sync", "--no-robot-collisions", "--sense-mypos", "--agent-port", "0",
                       "--monitor-port", "0", "--port-file", ports},
                      builtin.dir + "/sim.log");
  std::istringstream p(gs::test::wait_port(ports));
  std::string agent_port, monitor_port;
  p >> agent_port >> monitor_port;
  builtin.extra_client = {"--sim", std::string("127.0.0.1:") + agent_port, "--monitor-port", monitor_port};
  builtin.start_all();
  REQUIRE(builtin.wait_all(300.0) == 0);
  const json a0 = json::parse(gs::test::read_text(builtin.out() + "/best.json"));
  // the built-in walk's clients send each pbest's speed: gBest's is one its client's trials walked
  // (walk_forward: one trial an evaluation), as its client logged it
  REQUIRE(a0["speed"].is_number());
  const double speed = a0["speed"].get<double>();
  CHECK(speed > 0.05);
  CHECK(speed < 1.5);
  std::string client_logs;
  for (const auto& e : std::filesystem::directory_iterator(builtin.dir))
    if (e.path().filename().string().rfind("client", 0) == 0) client_logs += gs::test::read_text(e.path().string());
  char logged[64];
  std::snprintf(logged, sizeof logged, "speed %.4f m/s", speed);
  CHECK_THAT(client_logs, Catch::Contains(logged));

  // a CMA-ES swarm's clients send each fitness's measures, and the swap keeps its champion's
  // (5 clients on the same simulator, 3 generations)
  ClusterRun cmaes;
  cmaes.dir = gs::test::fresh_dir("command-walk-cmaes");
  cmaes.objective = "walk_forward";
  cmaes.algorithm = "cmaes";
  {
    // the shipped walk config with CMA-ES instead (CLPSO's own keys out, as run.sh --algorithm does)
    json config = json::parse(gs::test::read_text(GS_CONFIGS_DIR "/walk_forward.json"));
    for (const char* key : {"variant", "c2"}) config.erase(key);
    config["algorithm"] = "cmaes";
    std::ofstream(cmaes.dir + "/walk_cmaes.json") << config.dump();
  }
  cmaes.extra_master = {"--config", cmaes.dir + "/walk_cmaes.json"};
  cmaes.extra_client = builtin.extra_client;
  shorten(cmaes);
  cmaes.particles = 5;  // CMA-ES's smallest population
  cmaes.start_all();
  REQUIRE(cmaes.wait_all(300.0) == 0);
  sim.stop();
  CHECK(cmaes.logged_errors().empty());
  const json c = json::parse(gs::test::read_text(cmaes.out() + "/best.json"));
  REQUIRE(c["speed"].is_number());
  std::snprintf(logged, sizeof logged, "speed %.4f m/s", c["speed"].get<double>());
  std::string cmaes_logs;
  for (const auto& e : std::filesystem::directory_iterator(cmaes.dir))
    if (e.path().filename().string().rfind("client", 0) == 0) cmaes_logs += gs::test::read_text(e.path().string());
  CHECK_THAT(cmaes_logs, Catch::Contains(logged));
  for (const json& line : cmaes.history()) CHECK(line["gbest_speed"].is_number());

  ClusterRun command;
  command.dir = gs::test::fresh_dir("command-walk-command");
  command.objective = "command";
  command.extra_master = {"--config", GS_CONFIGS_DIR "/command/walk.json"};
  shorten(command);
  command.start_all();
  REQUIRE(command.wait_all(300.0) == 0);
  CHECK(builtin.logged_errors().empty());
  CHECK(command.logged_errors().empty());

  const json a = json::parse(gs::test::read_text(builtin.out() + "/best.json"));
  const json b = json::parse(gs::test::read_text(command.out() + "/best.json"));
  CHECK(a["quantity"] == "F");
  CHECK(b["quantity"] == "fitness");
  CHECK(b["sense"] == "maximised");
  CHECK(b["failed"] == 0);
  WARN("best F: built-in " << a["fitness"] << ", command " << b["fitness"]);
  // the same positions (same seed) walked by the same agent code: the same F, within the noise
  // of a walk on another server process
  CHECK(b["fitness"].get<double>() == Approx(a["fitness"].get<double>()).margin(0.02));
  CHECK(b["position"].get<std::vector<double>>().size() == 6);
}
