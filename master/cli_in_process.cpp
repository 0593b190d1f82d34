#include "master/cli_in_process.hpp"

#include "master/run_config.hpp"

#include "common/log.hpp"
#include "common/swarm/benchmarks.hpp"
#include "common/swarm/generation_runner.hpp"
#include "common/swarm/generational.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace gs::master {

namespace po = boost::program_options;

po::options_description in_process_options() {
  // NOTE: no default values here: a run's defaults are make_run_config's, the same in both modes
  po::options_description opts("Run settings (both modes; a flag given overrides the run config's key)");
  opts.add_options()
    ("objective", po::value<std::string>(),
     "benchmark function (default rastrigin): sphere, rosenbrock, ackley, griewank, weierstrass, rastrigin, "
     "noncont_rastrigin, schwefel, rot_ackley, rot_griewank, rot_weierstrass, rot_rastrigin, "
     "rot_noncont_rastrigin; the distributed mode also takes walk_* and command")
    ("dim", po::value<int>(), "number of dimensions of a benchmark (default 30)")
    ("swarms", po::value<int>(), "n, number of swarms (default 1: plain CLPSO)")
    ("particles", po::value<int>(), "k, particles per swarm (default 40)")
    ("evaluations", po::value<std::int64_t>(),
     "stop after this many fitness evaluations over all swarms (stop.max_evaluations; 0: no limit)")
    ("iterations", po::value<std::int64_t>(),
     "stop after this many moves (0: no limit; default 30 when no evaluation budget is given)")
    ("target", po::value<double>(), "stop once the best fitness is at or below this value")
    ("wall-seconds", po::value<double>(),
     "distributed mode: stop after the first round that ends this many seconds after the start (stop.wall_seconds)")
    ("seed", po::value<std::uint64_t>(), "run seed (default 1)")
    ("algorithm", po::value<std::string>(),
     "clpso (default), pso (particles), or pagmo2's cmaes, xnes, sade, pso_gen (one generation per round)")
    ("algorithm-config", po::value<std::string>(),
     "the settings of cmaes, xnes, sade or pso_gen as a JSON object in pagmo's names, e.g. "
     "'{\"sigma0\": 0.3}' (docs/optimizers.md lists them)")
    ("variant", po::value<std::string>(),
     "CLPSO settings of the released code or of the paper text: code (default: Pc of the code, m = 5 "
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
    ("boundary", po::value<std::string>(),
     "a move out of the search range: skip (CLPSO's rule: not evaluated, the default) or clamp (put on the "
     "bound, that velocity 0, evaluated)")
    ("no-adopt-migrant", "the particle whose pool entry gBest replaced keeps its own pbest")
    ("rotation-seed", po::value<std::uint64_t>(),
     "seed of the rotation matrix of the rot_* functions (default 2006, made as the released CLPSO code makes it)")
    ("json", "in-process: print one JSON object instead of a summary")
    ("progress-seconds", po::value<double>()->default_value(2.0),
     "in-process: seconds between progress lines on stderr (0: none)");
  return opts;
}

nlohmann::json config_with_flags(nlohmann::json file, const po::variables_map& vm) {
  using nlohmann::json;
  json f = file.is_null() ? json::object() : std::move(file);
  if (!f.is_object()) throw std::invalid_argument("run config: (top): expected a JSON object");
  // CLPSO's flags with another algorithm (an unknown name, or one of the wrong type, is
  // make_run_config's to report)
  std::string algorithm = "clpso";
  if (vm.count("algorithm")) algorithm = vm["algorithm"].as<std::string>();
  else if (f.contains("algorithm") && f["algorithm"].is_string()) algorithm = f["algorithm"].get<std::string>();
  const auto known = swarm::algorithm_names();
  if (std::ranges::find(known, algorithm) != known.end() && swarm::is_generational(swarm::parse_algorithm(algorithm)))
    for (const char* flag : {"variant", "refresh-gap", "w0", "w1", "c1", "c2", "vmax-fraction", "boundary", "no-adopt-migrant"})
      if (vm.count(flag))
        throw std::invalid_argument(std::string("--") + flag + " is a setting of clpso and pso; " + algorithm +
                                    " takes its settings in --algorithm-config");
  // each flag given, over its key
  auto put = [&]<class T>(const char* flag, const char* key, T) {
    if (vm.count(flag)) f[key] = vm[flag].as<T>();
  };
  put("objective", "objective", std::string());
  put("dim", "dim", 0);
  put("swarms", "swarms", 0);
  put("particles", "particles", 0);
  put("migration-period", "migration_period", 0);
  put("iterations", "iterations", std::int64_t{});
  put("seed", "seed", std::uint64_t{});
  put("algorithm", "algorithm", std::string());
  put("variant", "variant", std::string());
  put("refresh-gap", "refresh_gap", 0);
  put("w0", "w0", 0.0);
  put("w1", "w1", 0.0);
  put("c1", "c1", 0.0);
  put("c2", "c2", 0.0);
  put("vmax-fraction", "vmax_fraction", 0.0);
  put("boundary", "boundary", std::string());
  put("rotation-seed", "rotation_seed", std::uint64_t{});
  if (vm.count("no-adopt-migrant")) f["adopt_migrant"] = false;
  if (vm.count("algorithm-config")) {
    const json settings = json::parse(vm["algorithm-config"].as<std::string>(), nullptr, false);
    if (!settings.is_object())
      throw std::invalid_argument("--algorithm-config: expected a JSON object, got " + vm["algorithm-config"].as<std::string>());
    f["algorithm_config"] = settings;
  }
  if (vm.count("evaluations") || vm.count("target") || vm.count("wall-seconds")) {
    if (!f.contains("stop") || f["stop"].is_null()) f["stop"] = json::object();
    if (!f["stop"].is_object()) throw std::invalid_argument("run config: stop: expected an object");
    if (vm.count("evaluations")) f["stop"]["max_evaluations"] = vm["evaluations"].as<std::int64_t>();
    if (vm.count("target")) f["stop"]["target_fitness"] = vm["target"].as<double>();
    if (vm.count("wall-seconds")) f["stop"]["wall_seconds"] = vm["wall-seconds"].as<double>();
  }
  return f;
}

InProcessOptions read_in_process(const po::variables_map& vm) {
  InProcessOptions o;
  o.json = vm.count("json") > 0;
  o.progress_seconds = vm["progress-seconds"].as<double>();

  // the run as the distributed mode reads it: a benchmark function's
  o.config = run_config_of(vm);
  const std::string& objective = o.config.wire.objective;
  const auto names = swarm::benchmark_names();
  if (std::find(names.begin(), names.end(), objective) == names.end())
    throw std::invalid_argument("--in-process runs a benchmark function; objective \"" + objective +
                                "\" needs the distributed mode (--listen)");
  return o;
}

RunConfig run_config_of(const po::variables_map& vm) {
  nlohmann::json file;
  std::string dir = ".";
  if (vm.count("config")) {
    const std::string path = vm["config"].as<std::string>();
    file = read_config_file(path);
    // NOTE: not `dir = "."`, which GCC 12 flags with a false -Wrestrict (bug 105329)
    const std::string parent = std::filesystem::path(path).parent_path().string();
    if (!parent.empty()) dir = parent;
  }
  return make_run_config(config_with_flags(std::move(file), vm), dir);
}

int run_in_process(const InProcessOptions& options, std::ostream& out) {
  const auto& params = options.config.wire.swarm;
  const std::string& objective = options.config.wire.objective;
  const auto config = nlohmann::json::parse(options.config.wire.objective_config);
  const swarm::Benchmark bench =
      swarm::make_benchmark(objective, params.dimension(), config.value("rotation_seed", std::uint64_t{2006}));
  auto logger = gs::log::get("opt");

  // run, with a progress line on stderr every few seconds
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last = start;
  const swarm::RunResult r = swarm::run_swarms(params, swarm::serial_evaluator(bench.function), [&](const swarm::Progress& p) {
    if (options.progress_seconds <= 0.0) return;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last).count() < options.progress_seconds) return;
    last = now;
    logger->info("round {}: {} evaluations (+{} positions out of the search range, not evaluated), best f {:.6e}",
                 p.iteration, p.evaluations, p.out_of_range, p.best_fitness);
  });
  const double seconds = std::chrono::duration<double>(clock::now() - start).count();

  // the result
  if (options.json) {
    nlohmann::json j;
    j["algorithm"] = swarm::to_string(params.algorithm);
    const bool generational = swarm::is_generational(params.algorithm);
    j["variant"] = generational ? nlohmann::json(nullptr) : nlohmann::json(options.config.variant);
    if (generational) j["settings"] = nlohmann::json::parse(swarm::resolved_settings(params));
    j["objective"] = objective;
    j["dimension"] = params.dimension();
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
        << (swarm::is_generational(params.algorithm) ? swarm::resolved_settings(params) : options.config.variant + " variant")
        << ") on "
        << objective << ", " << params.dimension() << " dimensions, " << params.swarms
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
