// gs-table-clpso: the CLPSO paper's tables (Liang et al. 2006: Table IV, 30-D; Table III, 10-D)
// next to our runs over N seeds: by default our CLPSO (paper-text and released-code variants) and
// plain global-best PSO; with --algorithms, any of them and pagmo2's CMA-ES, xNES, SaDE and
// generational PSO (driven one generation per round, common/swarm/generational.hpp) at the same
// population and budget. Prints a Markdown table of mean +- std of the best fitness (f* = 0) per
// function, and with --json FILE every run's best.
#include "common/swarm/benchmarks.hpp"
#include "common/swarm/generation_runner.hpp"
#include "common/swarm/generational.hpp"
#include "common/swarm/published.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace po = boost::program_options;
namespace sw = gs::swarm;

namespace {

struct Stats {
  double mean = 0.0;
  double std = 0.0;
};

// mean and sample standard deviation
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(s.std / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

std::string cell(double mean, double std) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2e ± %.2e", mean, std);
  return buf;
}

// one column: a label and the settings of its runs
struct Setting {
  std::string label;
  sw::Params params;
  bool own = false;  // pagmo2's own run (one evolve of every generation), not our ask and tell
};

// the column of `name`: clpso (the released code's variant), clpso-paper, pso, a pagmo algorithm
// with its default settings, or NAME-own for pagmo2's own run of it
Setting setting_of(const std::string& name) {
  if (name.ends_with("-own")) {
    Setting s = setting_of(name.substr(0, name.size() - 4));
    if (!sw::is_generational(s.params.algorithm)) throw std::invalid_argument(name + ": only pagmo's algorithms have -own");
    s.label += ", pagmo's own evolve";
    s.own = true;
    return s;
  }
  if (name == "clpso-paper")
    return {"CLPSO paper variant", sw::with_variant(sw::default_params(sw::Algorithm::clpso), sw::Variant::paper)};
  const sw::Algorithm a = sw::parse_algorithm(name);
  if (a == sw::Algorithm::clpso) return {"CLPSO code variant", sw::with_variant(sw::default_params(a), sw::Variant::code)};
  if (a == sw::Algorithm::pso) return {"plain PSO (gbest)", sw::default_params(a)};
  return {"pagmo " + name, sw::default_params(a)};
}

// the published CLPSO mean and std of `name` at `dim` (10: Table III, 30: Table IV), if any
const char* kNone = "-";
std::string published_clpso(const std::string& name, int dim) {
  if (dim == 30)
    for (const auto& r : sw::published_table_iv)
      if (r.function == name) return cell(r.clpso_mean, r.clpso_std);
  if (dim == 10)
    for (const auto& r : sw::published_table_iii)
      if (r.function == name) return cell(r.mean, r.std);
  return kNone;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    po::options_description opts("gs-table-clpso");
    opts.add_options()("help,h", "print this help")
      ("seeds", po::value<int>()->default_value(30), "runs per function and algorithm")
      ("first-seed", po::value<std::uint64_t>()->default_value(1), "seed of the first run")
      ("dim", po::value<int>()->default_value(30), "dimensions (10: Table III's budget, 30: Table IV's)")
      ("particles", po::value<int>(), "particles, or population, of one swarm (default: 10 at D = 10, else 40)")
      ("evaluations", po::value<std::int64_t>(), "evaluations per run (default: 30 000 at D = 10, else 200 000)")
      ("functions", po::value<std::vector<std::string>>()->multitoken(),
       "functions to run (default: all 13 of Table IV that make_benchmark knows)")
      ("algorithms", po::value<std::vector<std::string>>()->multitoken(),
       "columns: clpso-paper, clpso (the released code's variant), pso, cmaes, xnes, sade, pso_gen "
       "(one generation per round, as a swarm runs them), or NAME-own for pagmo2's own run of one "
       "(one evolve call of every generation the budget allows) (default: clpso-paper clpso pso)")
      ("json", po::value<std::string>(), "also write every run's best fitness to this JSON file");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << '\n';
      return 0;
    }
    const int seeds = vm["seeds"].as<int>();
    const auto first = vm["first-seed"].as<std::uint64_t>();
    const int dim = vm["dim"].as<int>();
    const int particles = vm.count("particles") ? vm["particles"].as<int>() : (dim == 10 ? 10 : 40);
    const std::int64_t evaluations =
        vm.count("evaluations") ? vm["evaluations"].as<std::int64_t>() : (dim == 10 ? 30000 : 200000);
    std::vector<std::string> functions;
    if (vm.count("functions")) functions = vm["functions"].as<std::vector<std::string>>();
    else
      for (const auto& r : sw::published_table_iv) functions.emplace_back(r.function);
    std::vector<std::string> names{"clpso-paper", "clpso", "pso"};
    if (vm.count("algorithms")) names = vm["algorithms"].as<std::vector<std::string>>();
    std::vector<Setting> settings;
    for (const auto& n : names) settings.push_back(setting_of(n));

    std::cout << "D = " << dim << ", " << particles << " particles (population), " << evaluations
              << " evaluations, " << seeds << " seeds from " << first << "; mean ± std of the best f (f* = 0)\n\n"
              << "| f | function | published CLPSO |";
    for (const auto& s : settings) std::cout << ' ' << s.label << " |";
    std::cout << " published PSO-w |\n|---|---|---|";
    for (std::size_t i = 0; i < settings.size(); ++i) std::cout << "---|";
    std::cout << "---|\n";

    nlohmann::json runs = nlohmann::json::array();
    for (const auto& name : functions) {
      const sw::Benchmark bench = sw::make_benchmark(name, dim);
      const sw::PublishedResult* pub = nullptr;
      for (const auto& r : sw::published_table_iv)
        if (r.function == name) pub = &r;
      std::cout << "| " << (pub ? std::to_string(pub->number) : kNone) << " | " << name << " | "
                << published_clpso(name, dim) << " |";
      // our runs, seed by seed
      for (std::size_t c = 0; c < settings.size(); ++c) {
        std::vector<double> best;
        for (int i = 0; i < seeds; ++i) {
          sw::Params p = settings[c].params;
          p.particles = particles;
          p.max_evaluations = evaluations;
          p.seed = first + static_cast<std::uint64_t>(i);
          sw::apply_ranges(p, bench);
          if (settings[c].own) {
            const auto generations = static_cast<unsigned>(evaluations / particles - 1);
            best.push_back(sw::pagmo_reference(p, bench.function, 1, generations).fitness);
          } else {
            best.push_back(sw::run_swarms(p, sw::serial_evaluator(bench.function)).best.fitness);
          }
          runs.push_back({{"dim", dim}, {"function", name}, {"algorithm", names[c]}, {"seed", p.seed},
                          {"best_fitness", best.back()}});
        }
        const Stats st = stats(best);
        std::cout << ' ' << cell(st.mean, st.std) << " |" << std::flush;
      }
      std::cout << ' ' << (pub && dim == 30 ? cell(pub->psow_mean, pub->psow_std) : kNone) << " |\n";
    }
    if (vm.count("json")) std::ofstream(vm["json"].as<std::string>()) << runs.dump(1) << '\n';
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gs-table-clpso: " << e.what() << '\n';
    return 1;
  }
}
