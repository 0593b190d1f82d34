#include "master/cli_in_process.hpp"

#include "common/log.hpp"
#include "common/swarm/benchmarks.hpp"
#include "common/swarm/generation_runner.hpp"
#include "common/swarm/generational.hpp"

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace gs::master {

namespace po = boost::program_options;

po::options_description in_process_options() {
  po::options_description opts("In-process mode (--in-process)");
  opts.add_options()
    ("objective", po::value<std::string>()->default_value("rastrigin"),
     "benchmark function: sphere, rosenbrock, ackley, griewank, weierstrass, rastrigin, "
     "noncont_rastrigin, schwefel, rot_ackley, rot_griewank, rot_weierstrass, rot_rastrigin, "
     "rot_noncont_rastrigin")
    ("dim", po::value<int>()->default_value(30), "number of dimensions")
    ("swarms", po::value<int>()->default_value(1), "n, number of swarms (1: plain CLPSO)")
    ("particles", po::value<int>()->default_value(40), "k, particles per swarm")
    ("evaluations", po::value<std::int64_t>()->default_value(200000),
     "stop after this many fitness evaluations over all swarms (0: no limit)")
    ("iterations", po::value<std::int64_t>()->default_value(0),
     "stop after this many moves (0: no limit)")
    ("target", po::value<double>(), "stop once the best fitness is at or below this value")
    ("seed", po::value<std::uint64_t>()->default_value(1), "run seed")
    ("algorithm", po::value<std::string>()->default_value("clpso"),
     "clpso, pso (particles), or pagmo2's cmaes, xnes, sade, pso_gen (one generation per round)")
    ("algorithm-config", po::value<std::string>()->default_value("{}"),
     "the settings of cmaes, xnes, sade or pso_gen as a JSON object in pagmo's names, e.g. "
     "'{\"sigma0\": 0.3}' (docs/optimizers.md lists them)")
    ("variant", po::value<std::string>()->default_value("code"),
     "CLPSO settings of the released code or of the paper text: code (Pc of the code, m = 5 "
     "without reset, w 0.9->0.2; reproduces Liang et al.'s Table IV) or paper (Pc Eq. 10, "
     "m = 7, w 0.9->0.4)")
    ("migration-period", po::value<int>(), "P, rounds between exchanges (default 10)")
    ("refresh-gap", po::value<int>(), "m, overrides the variant's refreshing gap")
    ("w0", po::value<double>(), "initial inertia weight (default 0.9)")
    ("w1", po::value<double>(), "final inertia weight (overrides the variant's)")
    ("c1", po::value<double>(), "exemplar (CLPSO) or pbest (PSO) coefficient (default 1.49445)")
    ("c2", po::value<double>(),
     "coefficient of the term toward the swarm's best (default 0 for clpso, 1.49445 for pso)")
    ("vmax-fraction", po::value<double>(), "Vmax as a fraction of the range (default 0.2)")
    ("no-adopt-migrant", "the particle whose pool entry gBest replaced keeps its own pbest")
    ("rotation-seed", po::value<std::uint64_t>()->default_value(2006),
     "seed of the rotation matrix of the rot_* functions (made as the released CLPSO code makes it)")
    ("json", "print one JSON object instead of a summary")
    ("progress-seconds", po::value<double>()->default_value(2.0),
     "seconds between progress lines on stderr (0: none)");
  return opts;
}

InProcessOptions read_in_process(const po::variables_map& vm) {
  InProcessOptions o;
  o.objective = vm["objective"].as<std::string>();
  o.dimension = vm["dim"].as<int>();
  o.rotation_seed = vm["rotation-seed"].as<std::uint64_t>();
  o.variant = vm["variant"].as<std::string>();
  o.json = vm.count("json") > 0;
  o.progress_seconds = vm["progress-seconds"].as<double>();

  // algorithm defaults, then the variant, then explicit flags
  const swarm::Algorithm algorithm = swarm::parse_algorithm(vm["algorithm"].as<std::string>());
  if (swarm::is_generational(algorithm))
    for (const char* flag : {"variant", "refresh-gap", "w0", "w1", "c1", "c2", "vmax-fraction", "no-adopt-migrant"})
      if (vm.count(flag) && !vm[flag].defaulted())
        throw std::invalid_argument(std::string("--") + flag + " is a setting of clpso and pso; " +
                                    vm["algorithm"].as<std::string>() + " takes its settings in --algorithm-config");
  swarm::Params p = swarm::with_variant(swarm::default_params(algorithm),
                                        swarm::parse_variant(o.variant));
  p.swarms = vm["swarms"].as<int>();
  p.particles = vm["particles"].as<int>();
  p.max_evaluations = vm["evaluations"].as<std::int64_t>();
  p.max_iterations = vm["iterations"].as<std::int64_t>();
  p.seed = vm["seed"].as<std::uint64_t>();
  if (vm.count("target")) p.target_fitness = vm["target"].as<double>();
  if (vm.count("migration-period")) p.migration_period = vm["migration-period"].as<int>();
  if (vm.count("refresh-gap")) p.refresh_gap = vm["refresh-gap"].as<int>();
  if (vm.count("w0")) p.w0 = vm["w0"].as<double>();
  if (vm.count("w1")) p.w1 = vm["w1"].as<double>();
  if (vm.count("c1")) p.c1 = vm["c1"].as<double>();
  if (vm.count("c2")) p.c2 = vm["c2"].as<double>();
  if (vm.count("vmax-fraction")) p.vmax_fraction = vm["vmax-fraction"].as<double>();
  if (vm.count("no-adopt-migrant")) p.adopt_migrant = false;
  p.algorithm_config = vm["algorithm-config"].as<std::string>();

  // the objective's ranges, then the whole check
  swarm::apply_ranges(p, swarm::make_benchmark(o.objective, o.dimension, o.rotation_seed));
  swarm::validate(p);
  swarm::check_generational_settings(p);
  o.params = std::move(p);
  return o;
}

int run_in_process(const InProcessOptions& options, std::ostream& out) {
  const swarm::Benchmark bench =
      swarm::make_benchmark(options.objective, options.dimension, options.rotation_seed);
  auto logger = gs::log::get("opt");

  // run, with a progress line on stderr every few seconds
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last = start;
  const swarm::RunResult r = swarm::run_swarms(options.params, swarm::serial_evaluator(bench.function), [&](const swarm::Progress& p) {
    if (options.progress_seconds <= 0.0) return;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last).count() < options.progress_seconds) return;
    last = now;
    logger->info("round {}: {} evaluations (+{} positions out of the search range, not evaluated), best f {:.6e}",
                 p.iteration, p.evaluations, p.out_of_range, p.best_fitness);
  });
  const double seconds = std::chrono::duration<double>(clock::now() - start).count();

  // the result
  const auto& params = options.params;
  if (options.json) {
    nlohmann::json j;
    j["algorithm"] = swarm::to_string(params.algorithm);
    const bool generational = swarm::is_generational(params.algorithm);
    j["variant"] = generational ? nlohmann::json(nullptr) : nlohmann::json(options.variant);
    if (generational) j["settings"] = nlohmann::json::parse(swarm::resolved_settings(params));
    j["objective"] = options.objective;
    j["dimension"] = options.dimension;
    j["swarms"] = params.swarms;
    j["particles"] = params.particles;
    j["seed"] = params.seed;
    j["best_fitness"] = r.best.fitness;
    j["quantity"] = "f";
    j["sense"] = "minimised";
    j["evaluations"] = r.evaluations;
    j["out_of_range"] = r.out_of_range;
    j["iterations"] = r.iterations;
    j["migrations"] = r.migrations;
    j["stop_reason"] = swarm::to_string(r.stop);
    j["seconds"] = seconds;
    j["best_position"] = r.best.position;
    out << j.dump() << '\n';
  } else {
    out << swarm::to_string(params.algorithm) << " ("
        << (swarm::is_generational(params.algorithm) ? swarm::resolved_settings(params) : options.variant + " variant")
        << ") on "
        << options.objective << ", " << options.dimension << " dimensions, " << params.swarms
        << " swarm(s) of " << params.particles << " particles, seed " << params.seed << '\n'
        << "best f " << r.best.fitness << " (minimised) after " << r.evaluations << " evaluations ("
        << r.out_of_range << " more positions out of the search range, not evaluated), " << r.iterations
        << " iterations, " << r.migrations << " migrations (stopped on "
        << swarm::to_string(r.stop) << ", " << seconds << " s)\n"
        << "best position:";
    for (double x : r.best.position) out << ' ' << x;
    out << '\n';
  }
  return 0;
}

}  // namespace gs::master
