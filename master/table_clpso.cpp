// gs-table-clpso: the CLPSO paper's 30-D table (Liang et al. 2006, Table IV) next to our
// CLPSO (paper-text and released-code variants) and plain global-best PSO, over N seeds.
// Prints a Markdown table of mean +- std of the best fitness (f* = 0) per function.
#include "common/swarm/benchmarks.hpp"
#include "common/swarm/published.hpp"
#include "common/swarm/runner.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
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

}  // namespace

int main(int argc, char** argv) {
  try {
    po::options_description opts("gs-table-clpso");
    opts.add_options()("help,h", "print this help")
      ("seeds", po::value<int>()->default_value(30), "runs per function and algorithm")
      ("first-seed", po::value<std::uint64_t>()->default_value(1), "seed of the first run")
      ("dim", po::value<int>()->default_value(30), "dimensions")
      ("particles", po::value<int>()->default_value(40), "particles (one swarm)")
      ("evaluations", po::value<std::int64_t>()->default_value(200000), "evaluations per run")
      ("functions", po::value<std::vector<std::string>>()->multitoken(),
       "functions to run (default: all 13 of Table IV that make_benchmark knows)");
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
    std::vector<std::string> functions;
    if (vm.count("functions")) functions = vm["functions"].as<std::vector<std::string>>();
    else
      for (const auto& r : sw::published_table_iv) functions.emplace_back(r.function);

    // the three settings compared
    struct Setting {
      std::string label;
      sw::Params params;
    };
    const std::vector<Setting> settings{
        {"CLPSO paper variant", sw::with_variant(sw::default_params(sw::Algorithm::clpso), sw::Variant::paper)},
        {"CLPSO code variant", sw::with_variant(sw::default_params(sw::Algorithm::clpso), sw::Variant::code)},
        {"plain PSO (gbest)", sw::default_params(sw::Algorithm::pso)}};

    std::cout << "D = " << dim << ", " << vm["particles"].as<int>() << " particles, "
              << vm["evaluations"].as<std::int64_t>() << " evaluations, " << seeds
              << " seeds from " << first << "; mean ± std of the best f (f* = 0)\n\n"
              << "| f | function | published CLPSO |";
    for (const auto& s : settings) std::cout << ' ' << s.label << " |";
    std::cout << " published PSO-w |\n|---|---|---|";
    for (std::size_t i = 0; i < settings.size(); ++i) std::cout << "---|";
    std::cout << "---|\n";

    for (const auto& name : functions) {
      const sw::Benchmark bench = sw::make_benchmark(name, dim);
      const sw::PublishedResult* pub = nullptr;
      for (const auto& r : sw::published_table_iv)
        if (r.function == name) pub = &r;
      std::cout << "| " << (pub ? std::to_string(pub->number) : "-") << " | " << name << " | "
                << (pub && dim == 30 ? cell(pub->clpso_mean, pub->clpso_std) : "-") << " |";
      // our runs, seed by seed
      for (const auto& s : settings) {
        std::vector<double> best;
        for (int i = 0; i < seeds; ++i) {
          sw::Params p = s.params;
          p.particles = vm["particles"].as<int>();
          p.max_evaluations = vm["evaluations"].as<std::int64_t>();
          p.seed = first + static_cast<std::uint64_t>(i);
          sw::apply_ranges(p, bench);
          sw::Runner runner(p, sw::serial_evaluator(bench.function));
          best.push_back(runner.run().best.fitness);
        }
        const Stats st = stats(best);
        std::cout << ' ' << cell(st.mean, st.std) << " |" << std::flush;
      }
      std::cout << ' ' << (pub && dim == 30 ? cell(pub->psow_mean, pub->psow_std) : "-")
                << " |\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gs-table-clpso: " << e.what() << '\n';
    return 1;
  }
}
