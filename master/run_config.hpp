// The run config of a distributed PCLPSO run (run.json), read once by the master and turned into
// the parameters every swap and client gets. Example files: configs/rastrigin.json and
// configs/walk_forward.json. Every key is optional (flags of gaitswarm-master override the file):
//
//   {"swarms": 2, "particles": 4, "migration_period": 5, "iterations": 30, "seed": 1,
//    "algorithm": "clpso" | "pso" | "cmaes" | "xnes" | "sade" | "pso_gen", "variant": "code" | "paper",
//    "c1": 1.49445, "c2": 0.0, "w0": 0.9, "w1": 0.2, "refresh_gap": 5, "vmax_fraction": 0.2,
//    "adopt_migrant": true,                                  (clpso and pso only)
//    "algorithm_config": {"sigma0": 0.3, ...}   (cmaes, xnes, sade, pso_gen only: pagmo's settings,
//                       checked by swarm::check_generational_settings; docs/optimizers.md),
//    "objective": "walk_forward" | "rastrigin" | any name of gs::swarm::benchmark_names() | "command",
//    "dim": 30, "rotation_seed": 2006                        (benchmarks only),
//    "parameters": [{"name": "Ds", "lower": 0.04, "upper": 0.12}, ...]
//                  (walk objectives only: names of gs::agent::walk::GaitParams; lower and upper default
//                   to GaitParams::bounds(name)),
//                  (command: every parameter with its name, lower and upper; the names go into
//                   the params file); either may add "init_lower" and "init_upper", the range the
//                   first positions are drawn from (default: lower and upper; inside them), e.g.
//                   to start near a released parameter set,
//    "start_position": {"Ds": 0.12, ...} | [0.12, ...]   (every parameter: where particle 0 of
//                  swarm 0 starts, inside the bounds; the refine stage's is the first stage's best),
//    "objective_config": {"gait": "default" | "runs/prev/best.json" | {gait json}, "trial": {...}}
//                  (walks), or the command objective's (common/command/command_config.hpp:
//                   command, workdir, env, time_limit_s, params, fitness, sense, server),
//    "stop": {"target_fitness": null, "wall_seconds": null, "max_evaluations": 0},
//    "timeouts": {"client_s": 120, "swap_s": 300, "master_s": 600},
//    "refine": {"after": 0.45, "box": 0.3, "iterations": 150, "seed": 2, "starts": 1, "start_seconds": 0,
//               "keep_best": true}}
//                  (scripts/run.sh's second stage, scripts/lib/refine.py; a master runs one stage
//                   and accepts the key, an object, without acting on it)
//
// Defaults: the algorithm's (default_params), then the variant's settings (with_variant, default
// "code": the released CLPSO code's, which reproduces Liang et al.'s Table IV; "paper" is the
// paper text's), then each key; objective rastrigin in 30 dimensions; 30 iterations when neither
// "iterations" nor stop.max_evaluations is given (with only an evaluation budget, no iteration
// limit). A walk objective is any name starting with "walk".
// NOTE: "gait" given as a path that is not a preset name (a previous run's best.json, whose
// "gait" object is taken, or a plain gait file) is read by the master and sent inline, so the
// clients need no files; that is how the layered learning of §4.3 chains runs. A relative path
// is tried as given, then relative to the config file's folder.
// NOTE: the stop criterion is checked by the master at report rounds (every P rounds and the
// last one): max_iterations stops at exactly the runner's last round; a target or an evaluation
// budget may stop up to P - 1 rounds later than the in-process runner would.
#pragma once

#include "common/swarm/params.hpp"
#include "proto/cluster_messages.hpp"

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace gs::master {

/// A validated run.
struct RunConfig {
  /// What the swaps and clients get (the resolved objective_config included); wire.swarm is
  /// what the swarm core and the in-process runner take.
  proto::Params wire;
  bool walk = false;      ///< whether the objective is a walk (fitness reported as F = -value)
  std::string variant = "code";  ///< the CLPSO variant the defaults came from ("code" or "paper")
};

/// The number of iterations of a run whose config gives neither "iterations" nor
/// stop.max_evaluations.
inline constexpr std::int64_t kDefaultIterations = 30;

/// Whether `objective` names a walk objective (starts with "walk").
[[nodiscard]] bool is_walk_objective(const std::string& objective);

/// Builds the run from the parsed file (null: no file; the command line's flags are merged into
/// it first, config_with_flags) and the folder of the file (to resolve a relative gait path).
/// This is the one reader of a run's settings: the distributed master and the in-process runner
/// both take theirs from here, with the same defaults. Throws std::invalid_argument naming the key and the
/// value for an unknown key or algorithm, a value of the wrong type or out of range, a CLPSO key
/// given with a generational algorithm, a bad algorithm_config setting, or a gait file that
/// cannot be read.
[[nodiscard]] RunConfig make_run_config(const nlohmann::json& file, const std::string& config_dir = ".");

/// Reads and parses a run.json. Throws std::invalid_argument naming the file.
[[nodiscard]] nlohmann::json read_config_file(const std::string& path);

/// The gait JSON (gs::agent::walk::to_json) of a walk run's position: the run's base gait
/// (objective_config "gait") with the optimized values set. Throws std::invalid_argument when
/// the values do not form a valid gait.
[[nodiscard]] nlohmann::json gait_json_at(const proto::Params& wire, const std::vector<double>& position);

}  // namespace gs::master
