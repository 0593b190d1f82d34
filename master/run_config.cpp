#include "master/run_config.hpp"

#include "agent/walk/gait_params.hpp"
#include "common/command/command_config.hpp"
#include "common/cluster/fixed_cost.hpp"
#include "common/cluster/sense.hpp"
#include "common/cluster/messaging.hpp"
#include "common/swarm/benchmarks.hpp"
#include "common/swarm/generational.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <stdexcept>

namespace gs::master {

using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw std::invalid_argument("run config: " + key + ": " + what);
}

template <class T>
std::optional<T> get(const json& j, const std::string& key) {
  if (!j.is_object() || !j.contains(key) || j[key].is_null()) return std::nullopt;
  try {
    return j[key].get<T>();
  } catch (const json::exception&) {
    bad(key, "wrong type (" + j[key].dump() + ")");
  }
}

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read " + path);
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(path + " is not valid JSON");
  return j;
}

// a gait given as a path becomes the gait object it holds (or its "gait" object)
json resolve_gait(const json& gait, const std::string& config_dir) {
  if (!gait.is_string()) return gait;
  const std::string name = gait.get<std::string>();
  const auto presets = agent::walk::gait_preset_names();
  if (std::find(presets.begin(), presets.end(), name) != presets.end()) return gait;
  std::string path = name;
  if (!std::filesystem::exists(path) && std::filesystem::exists(std::filesystem::path(config_dir) / name))
    path = (std::filesystem::path(config_dir) / name).string();
  json j = read_json_file(path);
  if (j.is_object() && j.contains("gait") && j["gait"].is_object()) j = j["gait"];
  try {
    return agent::walk::to_json(agent::walk::gait_from_json(j));
  } catch (const std::exception& e) {
    bad("objective_config.gait", path + ": " + e.what());
  }
}

// the run's "parameters": each entry's name, lower and upper; `defaults` gives a name's bounds
// when the entry leaves them out (nothing: both must be given). `what` says why none is refused.
void read_parameters(const json& f, swarm::Params& p, const std::string& what,
                     const std::function<std::optional<agent::walk::Bounds>(const std::string& name, const std::string& key)>& defaults) {
  const json params = f.value("parameters", json::array());
  if (!params.is_array() || params.empty()) bad("parameters", what);
  p.lower.clear();
  p.upper.clear();
  p.names.clear();
  p.init_lower.clear();
  p.init_upper.clear();
  std::vector<std::optional<double>> init_lower, init_upper;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string key = "parameters[" + std::to_string(i) + "]";
    const json& e = params[i];
    if (!e.is_object()) bad(key, "expected {\"name\", \"lower\", \"upper\"}");
    const auto name = get<std::string>(e, "name");
    if (!name || name->empty()) bad(key + ".name", "missing (every parameter is named)");
    const std::optional<agent::walk::Bounds> b = defaults(*name, key);
    const auto lower = get<double>(e, "lower");
    const auto upper = get<double>(e, "upper");
    if (!lower && !b) bad(key + ".lower", "missing");
    if (!upper && !b) bad(key + ".upper", "missing");
    p.names.push_back(*name);
    p.lower.push_back(lower ? *lower : b->min);
    p.upper.push_back(upper ? *upper : b->max);
    for (const auto& k : e.items())
      if (k.key() != "name" && k.key() != "lower" && k.key() != "upper" && k.key() != "init_lower" &&
          k.key() != "init_upper" && k.key() != "comment")
        bad(key + "." + k.key(), "unknown key (name, lower, upper, init_lower, init_upper, comment)");
    init_lower.push_back(get<double>(e, "init_lower"));
    init_upper.push_back(get<double>(e, "init_upper"));
  }
  // an initialisation range where any parameter gives one (the others: their whole range);
  // swarm::validate checks that it lies inside the bounds
  const bool any = std::ranges::any_of(init_lower, [](const auto& v) { return v.has_value(); }) ||
                   std::ranges::any_of(init_upper, [](const auto& v) { return v.has_value(); });
  if (!any) return;
  for (std::size_t i = 0; i < params.size(); ++i) {
    p.init_lower.push_back(init_lower[i].value_or(p.lower[i]));
    p.init_upper.push_back(init_upper[i].value_or(p.upper[i]));
  }
}

// the run's "start_position", where particle 0 of swarm 0 starts: {"name": value} for every
// parameter, or a list in their order (swarm::validate checks it lies inside the bounds)
void read_start_position(const json& f, swarm::Params& p) {
  p.start_position.clear();
  if (!f.contains("start_position") || f["start_position"].is_null()) return;
  const json& sp = f["start_position"];
  const std::size_t dim = p.lower.size();
  auto value = [&](const json& v, const std::string& key) {
    if (!v.is_number()) bad(key, "expected a number, got " + v.dump());
    p.start_position.push_back(v.get<double>());
  };
  if (sp.is_array()) {
    if (sp.size() != dim) bad("start_position", "has " + std::to_string(sp.size()) + " values for " + std::to_string(dim) + " dimensions");
    for (std::size_t d = 0; d < dim; ++d) value(sp[d], "start_position[" + std::to_string(d) + "]");
    return;
  }
  if (!sp.is_object()) bad("start_position", "expected {\"name\": value, ...} or a list of numbers, got " + sp.dump());
  if (p.names.size() != dim) bad("start_position", "an object needs named parameters (give a list instead)");
  for (const auto& [name, v] : sp.items())
    if (std::find(p.names.begin(), p.names.end(), name) == p.names.end())
      bad("start_position." + name, "not one of the run's parameters");
  for (const auto& name : p.names) {
    if (!sp.contains(name)) bad("start_position", "lacks parameter '" + name + "'");
    value(sp[name], "start_position." + name);
  }
}

agent::walk::GaitParams base_gait(const json& gait) {
  if (gait.is_string()) return agent::walk::gait_preset(gait.get<std::string>());
  if (gait.is_object()) return agent::walk::gait_from_json(gait);
  return agent::walk::GaitParams{};
}

}  // namespace

bool is_walk_objective(const std::string& objective) { return cluster::is_walk_objective(objective); }

json read_config_file(const std::string& path) { return read_json_file(path); }

RunConfig make_run_config(const json& file, const std::string& config_dir) {
  const json f = file.is_null() ? json::object() : file;
  if (!f.is_object()) bad("(top)", "expected a JSON object");
  static const std::set<std::string> known = {
      "swarms", "particles", "migration_period", "iterations", "seed", "algorithm", "variant", "c1", "c2", "w0", "w1",
      "refresh_gap", "vmax_fraction", "adopt_migrant", "boundary", "objective", "dim", "rotation_seed", "parameters",
      "objective_config", "stop", "timeouts", "comment", "algorithm_config", "refine", "start_position", "validate"};
  for (const auto& [key, value] : f.items())
    if (!known.count(key)) bad(key, "unknown key");
  // the second stage of scripts/run.sh (scripts/lib/refine.py checks its keys): one master runs one stage
  if (f.contains("refine") && !f["refine"].is_object()) bad("refine", "expected an object (scripts/lib/refine.py)");
  // what scripts/run.sh does after the search (scripts/lib/validate.py checks its keys)
  if (f.contains("validate") && !f["validate"].is_object()) bad("validate", "expected an object (scripts/lib/validate.py)");

  // the algorithm's defaults, the variant, then every key, then the flags
  swarm::Algorithm algorithm = swarm::Algorithm::clpso;
  try {
    algorithm = swarm::parse_algorithm(get<std::string>(f, "algorithm").value_or("clpso"));
  } catch (const std::invalid_argument& e) {
    bad("algorithm", e.what());
  }
  if (swarm::is_generational(algorithm)) {
    // CLPSO's and PSO's own keys mean nothing to pagmo's algorithms
    for (const char* key : {"variant", "c1", "c2", "w0", "w1", "refresh_gap", "vmax_fraction", "adopt_migrant", "boundary"})
      if (f.contains(key))
        bad(key, std::string("a setting of clpso and pso; ") + std::string(swarm::to_string(algorithm)) +
                     " takes its settings in algorithm_config");
  }
  RunConfig rc;
  rc.variant = get<std::string>(f, "variant").value_or("code");
  swarm::Params p = swarm::with_variant(swarm::default_params(algorithm), swarm::parse_variant(rc.variant));
  p.swarms = get<int>(f, "swarms").value_or(p.swarms);
  p.particles = get<int>(f, "particles").value_or(p.particles);
  p.migration_period = get<int>(f, "migration_period").value_or(p.migration_period);
  p.seed = get<std::uint64_t>(f, "seed").value_or(p.seed);
  p.c1 = get<double>(f, "c1").value_or(p.c1);
  p.c2 = get<double>(f, "c2").value_or(p.c2);
  p.w0 = get<double>(f, "w0").value_or(p.w0);
  p.w1 = get<double>(f, "w1").value_or(p.w1);
  p.refresh_gap = get<int>(f, "refresh_gap").value_or(p.refresh_gap);
  p.vmax_fraction = get<double>(f, "vmax_fraction").value_or(p.vmax_fraction);
  p.adopt_migrant = get<bool>(f, "adopt_migrant").value_or(p.adopt_migrant);
  try {
    p.boundary = swarm::parse_boundary(get<std::string>(f, "boundary").value_or("skip"));
  } catch (const std::invalid_argument& e) {
    bad("boundary", e.what());
  }
  if (f.contains("algorithm_config")) {
    if (!f["algorithm_config"].is_object()) bad("algorithm_config", "expected an object");
    p.algorithm_config = f["algorithm_config"].dump();
  }
  const json stop = f.value("stop", json::object());
  const json timeouts = f.value("timeouts", json::object());
  if (!stop.is_object()) bad("stop", "expected an object");
  if (!timeouts.is_object()) bad("timeouts", "expected an object");
  // the stop: what is given; neither a number of iterations nor of evaluations: 30 iterations
  p.max_evaluations = get<std::int64_t>(stop, "max_evaluations").value_or(0);
  p.max_iterations = get<std::int64_t>(f, "iterations").value_or(p.max_evaluations > 0 ? 0 : kDefaultIterations);
  if (auto t = get<double>(stop, "target_fitness")) p.target_fitness = *t;

  // the objective: a benchmark's ranges, the walk's chosen gait parameters, or a command's named ones
  const std::string objective = get<std::string>(f, "objective").value_or("rastrigin");
  json objective_config = f.value("objective_config", json::object());
  if (!objective_config.is_object()) bad("objective_config", "expected an object");
  rc.walk = is_walk_objective(objective);
  if (rc.walk) {
    read_parameters(f, p, "a walk objective needs a non-empty list of gait parameters",
                    [](const std::string& name, const std::string& key) -> std::optional<agent::walk::Bounds> {
                      try {
                        return agent::walk::GaitParams::bounds(name);
                      } catch (const std::exception& ex) {
                        bad(key + ".name", ex.what());
                      }
                    });
    if (objective_config.contains("gait"))
      objective_config["gait"] = resolve_gait(objective_config["gait"], config_dir);
    try {
      (void)base_gait(objective_config.value("gait", json("default")));
    } catch (const std::exception& e) {
      bad("objective_config.gait", e.what());
    }
  } else if (objective == "command") {
    // an external program: every parameter named, with its bounds
    read_parameters(f, p, "a command objective needs a non-empty list of {\"name\", \"lower\", \"upper\"}",
                    [](const std::string&, const std::string&) { return std::optional<agent::walk::Bounds>(); });
    // a relative base params file is tried as given, then beside the config file
    if (objective_config.contains("params") && objective_config["params"].is_object() &&
        objective_config["params"].contains("base") && objective_config["params"]["base"].is_string()) {
      const std::string base = objective_config["params"]["base"].get<std::string>();
      if (!base.empty() && base[0] != '/' && base[0] != '$' && !std::filesystem::exists(base) &&
          std::filesystem::exists(std::filesystem::path(config_dir) / base))
        objective_config["params"]["base"] = std::filesystem::absolute(std::filesystem::path(config_dir) / base).string();
    }
    try {
      (void)command::parse_command_config(p.names, objective_config);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("run config: ") + e.what());
    }
  } else {
    const int dim = get<int>(f, "dim").value_or(30);
    const auto rotation = get<std::uint64_t>(f, "rotation_seed").value_or(2006);
    swarm::apply_ranges(p, swarm::make_benchmark(cluster::benchmark_of(objective), dim, rotation));
    objective_config["rotation_seed"] = rotation;
  }
  read_start_position(f, p);
  swarm::validate(p);  // names start_position[d] outside the range
  swarm::check_generational_settings(p);

  // what only a distributed run has: the objective's name and config, the wall budget, the timeouts
  rc.wire.swarm = std::move(p);
  rc.wire.objective = objective;
  rc.wire.objective_config = objective_config.dump();
  rc.wire.wall_seconds = get<double>(stop, "wall_seconds");
  rc.wire.client_timeout_s = get<double>(timeouts, "client_s").value_or(rc.wire.client_timeout_s);
  rc.wire.swap_timeout_s = get<double>(timeouts, "swap_s").value_or(rc.wire.swap_timeout_s);
  rc.wire.master_timeout_s = get<double>(timeouts, "master_s").value_or(rc.wire.master_timeout_s);
  if (auto e = proto::validate(proto::ClusterMessage{proto::kClusterProtocolVersion, "x", rc.wire}))
    bad(e->field, e->reason);
  return rc;
}

json gait_json_at(const proto::Params& wire, const std::vector<double>& position) {
  const json config = json::parse(wire.objective_config);
  const agent::walk::GaitParams base = base_gait(config.value("gait", json("default")));
  json values = json::object();
  for (std::size_t d = 0; d < position.size() && d < wire.swarm.names.size(); ++d)
    values[wire.swarm.names[d]] = position[d];
  return agent::walk::to_json(agent::walk::gait_from_json(values, base));
}

}  // namespace gs::master
