// gaitswarm-agent evaluate: scores one position of a command-objective run config again, as a
// particle's evaluation does (common/command/command_objective.hpp), several times, each with a
// fresh server when the config asks for one per evaluation. For "what does a run's best score on
// another server": the config's server can be replaced on the command line (e.g. a real
// rcssserver3d, docs/command-objective.md).
#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <spdlog/fmt/fmt.h>
#include <stdexcept>

#include "agent/cli.hpp"
#include "agent/cli_common.hpp"
#include "common/cluster/evaluation_failed.hpp"
#include "common/command/command_objective.hpp"
#include "common/log.hpp"

namespace gs::agent {

namespace po = boost::program_options;
using nlohmann::json;

namespace {

json read_json(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(std::string(what) + ": cannot read " + path);
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::invalid_argument(std::string(what) + ": " + path + " is not a JSON object");
  return j;
}

// the position to score, in the config's parameter order: a best.json's (by name), or the
// middle of every parameter's bounds
std::vector<double> position_of(const json& parameters, const std::string& file, bool center) {
  std::vector<double> x;
  if (center) {
    for (const auto& p : parameters) x.push_back((p.at("lower").get<double>() + p.at("upper").get<double>()) / 2.0);
    return x;
  }
  const json best = read_json(file, "--position");
  if (!best.contains("names") || !best.contains("position"))
    throw std::invalid_argument("--position: " + file + " has no \"names\" and \"position\" (a best.json has both)");
  const auto names = best["names"].get<std::vector<std::string>>();
  const auto values = best["position"].get<std::vector<double>>();
  if (names.size() != values.size()) throw std::invalid_argument("--position: " + file + ": names and position differ in length");
  for (const auto& p : parameters) {
    const std::string name = p.at("name").get<std::string>();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::invalid_argument("--position: " + file + " has no value of " + name);
    x.push_back(values[static_cast<std::size_t>(it - names.begin())]);
  }
  return x;
}

}  // namespace

int run_evaluate(const std::vector<std::string>& args) {
  po::options_description opts(
      "usage: gaitswarm-agent evaluate --config RUN.json (--position best.json | --center) [options]\n\n"
      "Scores one position of a command-objective run config (configs/command/*.json) as a particle's\n"
      "evaluation does, --repeats times (a fresh server each time when the config starts one per\n"
      "evaluation), and prints each fitness and their mean. --server-command replaces the config's\n"
      "server, e.g. a real rcssserver3d:\n"
      "  --server-command 'exec rcssserver3d --script-path rcssserver3d.rb --agent-port {port} --server-port {mport}'\n"
      "  --server-workdir \"$RCSS_SYNC_BALL\"\n\noptions");
  opts.add_options()("help,h", "show this help")
      ("config", po::value<std::string>(), "the run config (objective \"command\"; required)")
      ("position", po::value<std::string>(), "a run's best.json (its names and position)")
      ("center", "the middle of every parameter's bounds instead (the released values of configs/command/utav_*.json)")
      ("repeats", po::value<int>()->default_value(3), "evaluations, 1..100")
      ("server-command", po::value<std::string>(), "a server command template instead of the config's ({port}, {mport})")
      ("server-workdir", po::value<std::string>(), "its working directory")
      ("json", "print one JSON object at the end: fitness values, mean, position")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, off");
  auto log = gs::log::get("evaluate");
  po::variables_map vm;
  if (int rc = parse_subcommand("evaluate", opts, args, vm); rc >= 0) return rc;
  try {
    if (!vm.count("config")) throw std::invalid_argument("--config RUN.json is required");
    if (vm.count("position") == vm.count("center")) throw std::invalid_argument("give one of --position FILE and --center");
    const int repeats = vm["repeats"].as<int>();
    if (repeats < 1 || repeats > 100) throw std::invalid_argument("--repeats must be 1..100, got " + std::to_string(repeats));
    const std::string config_path = vm["config"].as<std::string>();
    const json run = read_json(config_path, "--config");
    if (run.value("objective", std::string()) != "command")
      throw std::invalid_argument("--config: " + config_path + " is not a command objective's run config (for a walk: gaitswarm-agent trial)");
    const json parameters = run.value("parameters", json::array());
    if (!parameters.is_array() || parameters.empty()) throw std::invalid_argument("--config: " + config_path + " has no parameters");
    std::vector<std::string> names;
    for (const auto& p : parameters) names.push_back(p.at("name").get<std::string>());
    json objective_config = run.value("objective_config", json::object());
    if (vm.count("server-command")) {
      objective_config["server"] = {{"per", "evaluation"}, {"command", vm["server-command"].as<std::string>()}};
      if (vm.count("server-workdir")) objective_config["server"]["workdir"] = vm["server-workdir"].as<std::string>();
    } else if (vm.count("server-workdir")) {
      throw std::invalid_argument("--server-workdir goes with --server-command");
    }
    const std::vector<double> x =
        position_of(parameters, vm.count("position") ? vm["position"].as<std::string>() : std::string(), vm.count("center") > 0);

    command::CommandConfig config = command::parse_command_config(names, objective_config);
    command::CommandContext context;
    context.run_seed = run.value("seed", std::uint64_t{1});
    std::error_code ec;
    context.sim_program = command::sibling_sim_program(std::filesystem::read_symlink("/proc/self/exe", ec).string());
    command::CommandObjective objective(std::move(config), std::move(context));
    json values = json::array();
    double sum = 0.0;
    int failed = 0;
    for (int r = 0; r < repeats; ++r) {
      try {
        const command::CommandRun result = objective.run(x);
        std::cout << fmt::format("evaluation {}: fitness {:.6g} ({:.1f} s)", r + 1, result.fitness, result.seconds) << std::endl;
        values.push_back(result.fitness);
        sum += result.fitness;
      } catch (const cluster::EvaluationFailed& e) {
        ++failed;
        std::cout << fmt::format("evaluation {}: failed ({}): {}", r + 1, e.kind(), e.what()) << std::endl;
        values.push_back(nullptr);
      }
    }
    const int ok = repeats - failed;
    const double mean = ok > 0 ? sum / ok : std::nan("");
    std::cout << fmt::format("mean fitness {:.6g} over {} evaluations{}", mean, ok,
                             failed > 0 ? fmt::format(" ({} failed)", failed) : std::string())
              << std::endl;
    if (vm.count("json")) {
      json out = {{"config", config_path}, {"names", names}, {"position", x}, {"fitness", values},
                  {"mean", ok > 0 ? json(mean) : json(nullptr)}, {"failed", failed}};
      std::cout << out.dump() << std::endl;
    }
    return ok > 0 ? 0 : 2;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}

}  // namespace gs::agent
