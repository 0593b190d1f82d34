// The in-process mode of gaitswarm-master: the whole PCLPSO run (n swarms, the master/swap
// exchange in memory) on one of the CLPSO paper's benchmark functions, for tests, baselines and
// tables. The distributed mode (--listen) is master.hpp.
#pragma once

#include "master/run_config.hpp"

#include <boost/program_options.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace gs::master {

/// What an in-process run needs, read from the command line (and --config).
struct InProcessOptions {
  RunConfig config;               ///< validated: config.wire.swarm is what the runner takes
  bool json = false;              ///< print one JSON object instead of a summary
  double progress_seconds = 2.0;  ///< seconds between progress lines on stderr (0: none)
};

/// The run settings on gaitswarm-master's command line (--objective, --dim, --swarms, ...): both
/// modes take them, and a flag given overrides the run config's key.
[[nodiscard]] boost::program_options::options_description in_process_options();

/// The run config `file` (an object, or null for none) with every run-setting flag that was
/// given on the command line written over its key (--particles: "particles", --evaluations:
/// stop.max_evaluations, --no-adopt-migrant: "adopt_migrant": false, ...). Throws
/// std::invalid_argument for --algorithm-config that is not a JSON object, or a CLPSO flag
/// given with a generational algorithm.
[[nodiscard]] nlohmann::json config_with_flags(nlohmann::json file, const boost::program_options::variables_map& vm);

/// The run of the command line: --config's file (if given; a relative gait path in it is found
/// beside it) with the flags over it (config_with_flags), read by make_run_config. Both modes'.
[[nodiscard]] RunConfig run_config_of(const boost::program_options::variables_map& vm);

/// Builds the options of a run from parsed command-line values: --config's file (if given) with
/// the flags over it, read by make_run_config like the distributed mode's, so both have the same
/// defaults (the algorithm's, then the variant's, then every key). Throws std::invalid_argument
/// naming a bad value (an unknown objective or algorithm, a parameter validate() rejects, a
/// setting check_generational_settings rejects, a CLPSO flag given with a generational
/// algorithm, or an objective that is not a benchmark function).
[[nodiscard]] InProcessOptions read_in_process(const boost::program_options::variables_map& vm);

/// Runs the whole optimisation (swarm::run_swarms) and prints the result to `out`: with
/// options.json one JSON object (algorithm, objective, dimension, swarms, particles, seed,
/// variant (null for a generational algorithm, which has "settings" instead), quantity "f",
/// sense "minimised", best_fitness, evaluations, out_of_range (positions not evaluated because
/// they lay outside the search range), iterations, migrations, stop_reason, seconds,
/// best_position), else a summary.
/// Progress goes to the "opt" logger on stderr. Returns the process exit code (0).
int run_in_process(const InProcessOptions& options, std::ostream& out);

}  // namespace gs::master
