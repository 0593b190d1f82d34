// The in-process mode of gaitswarm-master: the whole PCLPSO run (n swarms, the master/swap
// exchange in memory) on one of the CLPSO paper's benchmark functions, for tests, baselines and
// tables. The distributed mode (--listen) is master.hpp.
#pragma once

#include "common/swarm/params.hpp"

#include <boost/program_options.hpp>
#include <cstdint>
#include <ostream>
#include <string>

namespace gs::master {

/// What an in-process run needs, read from the command line.
struct InProcessOptions {
  std::string objective = "rastrigin";  ///< a name of gs::swarm::benchmark_names()
  int dimension = 30;
  std::uint64_t rotation_seed = 2006;   ///< seed of the rotated functions' matrix
  swarm::Params params;                 ///< validated, with the objective's ranges
  std::string variant = "code";         ///< the CLPSO variant the defaults came from
  bool json = false;                    ///< print one JSON object instead of a summary
  double progress_seconds = 2.0;        ///< seconds between progress lines on stderr (0: none)
};

/// The command-line options of the in-process mode (--objective, --dim, --swarms, ...).
[[nodiscard]] boost::program_options::options_description in_process_options();

/// Builds the options of a run from parsed command-line values: the algorithm's defaults, then
/// the variant's settings, then every explicit flag. Throws std::invalid_argument naming a bad
/// value (an unknown objective or algorithm, a parameter validate() rejects, a setting
/// check_generational_settings rejects, or a CLPSO flag given with a generational algorithm).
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
