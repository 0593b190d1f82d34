#include "common/swarm/generational.hpp"

#include "common/swarm/benchmarks.hpp"
#include "common/swarm/generation_runner.hpp"

#include <catch2/catch.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sw = gs::swarm;

namespace {

sw::Params setup(sw::Algorithm algorithm, const std::string& function, int dim, int particles, std::int64_t iterations,
                 const std::string& config = "{}") {
  sw::Params p;
  p.algorithm = algorithm;
  p.algorithm_config = config;
  p.particles = particles;
  p.max_iterations = iterations > 0 ? iterations : 1000;
  p.seed = 11;
  sw::apply_ranges(p, sw::make_benchmark(function, dim));
  return p;
}

// pagmo2's own run on the benchmark: `calls` evolve calls of `generations` each
sw::PoolEntry pagmo_run(const sw::Params& p, const std::string& function, unsigned calls, unsigned generations) {
  return sw::pagmo_reference(p, sw::make_benchmark(function, p.dimension()).function, calls, generations);
}

// our ask/tell drive of one swarm for `rounds` rounds (round 0 included) on the benchmark
void drive(sw::Generational& g, const std::string& function, int dim, std::int64_t rounds) {
  const auto bench = sw::make_benchmark(function, dim);
  while (g.round() < rounds) {
    std::vector<std::optional<double>> told;
    for (const auto& x : g.ask()) told.emplace_back(bench(x));
    g.tell(told);
  }
}

}  // namespace

TEST_CASE("ask and tell give pagmo2's own run of one generation per evolve, bit for bit", "[unit][generational]") {
  const auto a = GENERATE(sw::Algorithm::cmaes, sw::Algorithm::xnes, sw::Algorithm::sade, sw::Algorithm::pso_gen);
  const int dim = GENERATE(4, 5);
  const sw::Params p = setup(a, "rastrigin", dim, 11, 30);
  INFO(sw::to_string(a) << ", " << dim << "-D, 11 individuals");
  sw::Generational g(p, 0);
  drive(g, "rastrigin", dim, 31);  // round 0 and 30 generations
  const sw::PoolEntry ref = pagmo_run(p, "rastrigin", 30, 1);
  // the best found is pagmo's champion (the best individual it ever held), position and value
  CHECK(g.best().fitness == ref.fitness);
  CHECK(g.best().position == ref.position);
}

TEST_CASE("one evolve call of G generations equals G rounds where pagmo's draws allow it", "[unit][generational]") {
  // CMA-ES and xNES when k * D is even (std::normal_distribution keeps no spare value between
  // calls), SaDE always; generational PSO never (it restarts from its memories at every call)
  struct Case {
    sw::Algorithm algorithm;
    int dim;
    bool same;
  };
  const auto c = GENERATE(Case{sw::Algorithm::cmaes, 4, true}, Case{sw::Algorithm::cmaes, 5, false},
                          Case{sw::Algorithm::xnes, 4, true}, Case{sw::Algorithm::xnes, 5, false},
                          Case{sw::Algorithm::sade, 5, true}, Case{sw::Algorithm::pso_gen, 4, false});
  const sw::Params p = setup(c.algorithm, "rastrigin", c.dim, 11, 25);
  INFO(sw::to_string(c.algorithm) << ", " << c.dim << "-D x 11");
  sw::Generational g(p, 0);
  drive(g, "rastrigin", c.dim, 26);
  const sw::PoolEntry one_call = pagmo_run(p, "rastrigin", 1, 25);
  CHECK((g.best().fitness == one_call.fitness && g.best().position == one_call.position) == c.same);
}

TEST_CASE("the in-process runner of one swarm is pagmo2's own run", "[unit][generational]") {
  const auto a = GENERATE(sw::Algorithm::cmaes, sw::Algorithm::sade);
  sw::Params p = setup(a, "griewank", 6, 10, 40);
  const auto bench = sw::make_benchmark("griewank", 6);
  const sw::RunResult r = sw::GenerationRunner(p, sw::serial_evaluator(bench.function)).run();
  const sw::PoolEntry ref = pagmo_run(p, "griewank", 40, 1);
  CHECK(r.best.fitness == ref.fitness);
  CHECK(r.best.position == ref.position);
  CHECK(r.iterations == 40);
  CHECK(r.evaluations == 41 * 10);
  CHECK(r.stop == sw::StopReason::iterations);
  // run_swarms picks this runner
  CHECK(sw::run_swarms(p, sw::serial_evaluator(bench.function)).best.fitness == r.best.fitness);
}

TEST_CASE("a CMA-ES swarm saved between rounds and loaded goes on bit for bit", "[unit][generational]") {
  const sw::Params p = setup(sw::Algorithm::cmaes, "ackley", 5, 8, 0);
  sw::Generational whole(p, 0);
  drive(whole, "ackley", 5, 30);
  sw::Generational first(p, 0);
  drive(first, "ackley", 5, 12);
  const std::string state = first.save();
  CHECK(state.find("\"archive\"") != std::string::npos);
  sw::Generational resumed(p, 0, state);
  CHECK(resumed.round() == 12);
  CHECK(resumed.best().fitness == first.best().fitness);
  drive(resumed, "ackley", 5, 30);
  CHECK(resumed.best().fitness == whole.best().fitness);
  CHECK(resumed.best().position == whole.best().position);
  CHECK(resumed.ask() == whole.ask());
  // a state before round 0 loads too, and a state of another swarm does not
  sw::Generational fresh(p, 0, sw::Generational(p, 0).save());
  CHECK(fresh.round() == 0);
  sw::Params other = p;
  other.particles = 9;
  CHECK_THROWS_WITH(sw::Generational(other, 0, state), Catch::Contains("of another swarm"));
  CHECK_THROWS_WITH(sw::Generational(p, 0, "{}"), Catch::Contains("not a saved swarm"));
}

TEST_CASE("a generation's values go back in the order asked, a wrong tell is refused", "[unit][generational]") {
  sw::Generational g(setup(sw::Algorithm::xnes, "sphere", 3, 6, 0), 0);
  CHECK_THROWS_AS(g.tell(std::vector<std::optional<double>>(6, 1.0)), std::logic_error);
  const auto first = g.ask();
  CHECK(first.size() == 6);
  CHECK(g.ask() == first);  // asked again until told
  CHECK_THROWS_AS(g.tell(std::vector<std::optional<double>>(5, 1.0)), std::invalid_argument);
  CHECK_THROWS_AS((void)g.save(), std::logic_error);
  std::vector<std::optional<double>> told(6);
  for (std::size_t i = 0; i < told.size(); ++i) told[i] = static_cast<double>(i);
  told[3] = std::nullopt;
  g.tell(told);
  CHECK(g.best().fitness == 0.0);
  CHECK(g.best().position == first[0]);
  CHECK(g.round() == 1);
  CHECK(g.ask() != first);
}

TEST_CASE("best-individual migration: SaDE and generational PSO take a better migrant, CMA-ES and xNES none",
          "[unit][generational]") {
  const auto a = GENERATE(sw::Algorithm::cmaes, sw::Algorithm::xnes, sw::Algorithm::sade, sw::Algorithm::pso_gen);
  const sw::Params p = setup(a, "sphere", 3, 8, 0);
  sw::Generational g(p, 0);
  drive(g, "sphere", 3, 3);
  const sw::PoolEntry migrant{{0.0, 0.0, 0.0}, 0.0};
  const bool takes = a == sw::Algorithm::sade || a == sw::Algorithm::pso_gen;
  INFO(sw::to_string(a));
  CHECK(g.accept_migrant(migrant) == takes);
  CHECK((g.best().fitness == 0.0) == takes);
  // its own best, or a worse one, is not taken
  CHECK_FALSE(g.accept_migrant(g.best()));
  CHECK_FALSE(g.accept_migrant(sw::PoolEntry{{1.0, 1.0, 1.0}, 1e300}));
}

TEST_CASE("positions outside the search range are not evaluated", "[unit][generational]") {
  // CMA-ES without force_bounds and with a wide start leaves the box often in 10-D
  sw::Params p = setup(sw::Algorithm::cmaes, "schwefel", 10, 10, 20, R"({"force_bounds": false})");
  const auto bench = sw::make_benchmark("schwefel", 10);
  std::int64_t called = 0;
  const auto counting = [&](const std::vector<std::vector<double>>& xs) {
    called += static_cast<std::int64_t>(xs.size());
    for (const auto& x : xs) CHECK(sw::in_search_range(p, x));
    return sw::serial_evaluator(bench.function)(xs);
  };
  const sw::RunResult r = sw::GenerationRunner(p, counting).run();
  CHECK(r.out_of_range > 0);
  CHECK(r.evaluations == called);
  CHECK(r.evaluations + r.out_of_range == 21 * 10);
}

TEST_CASE("bad algorithm names and settings are refused with the key named", "[unit][generational]") {
  CHECK_THROWS_WITH(sw::parse_algorithm("cmaez"), Catch::Contains("'cmaez'") && Catch::Contains("cmaes, xnes, sade, pso_gen"));
  auto refused = [](sw::Algorithm a, const std::string& config, int particles = 10) {
    sw::Params p = setup(a, "sphere", 3, particles, 5, config);
    try {
      sw::check_generational_settings(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK_THAT(refused(sw::Algorithm::cmaes, R"({"sigma0": 2})"),
             Catch::Contains("algorithm_config.sigma0 = 2 is out of range (allowed: greater than 0 and at most 1)"));
  CHECK_THAT(refused(sw::Algorithm::cmaes, R"({"cc": 1.5})"), Catch::Contains("algorithm_config.cc") && Catch::Contains("or -1"));
  CHECK_THAT(refused(sw::Algorithm::cmaes, R"({"gen": 5})"),
             Catch::Contains("algorithm_config.gen is not a setting here: one generation per round"));
  CHECK_THAT(refused(sw::Algorithm::xnes, R"({"memory": false})"), Catch::Contains("algorithm_config.memory"));
  CHECK_THAT(refused(sw::Algorithm::sade, R"({"ftol": 1e-6})"), Catch::Contains("algorithm_config.ftol"));
  CHECK_THAT(refused(sw::Algorithm::sade, R"({"sigma": 1})"),
             Catch::Contains("algorithm_config.sigma is not a setting of sade (its settings: variant, variant_adptv)"));
  CHECK_THAT(refused(sw::Algorithm::sade, R"({"variant_adptv": 2})"),
             Catch::Contains("algorithm_config.variant_adptv = 2") && Catch::Contains("not one generation per round"));
  CHECK_THAT(refused(sw::Algorithm::sade, R"({"variant": 3.5})"), Catch::Contains("algorithm_config.variant = 3.5 is not an integer"));
  CHECK_THAT(refused(sw::Algorithm::pso_gen, R"({"neighb_type": 7})"), Catch::Contains("algorithm_config.neighb_type = 7"));
  CHECK_THAT(refused(sw::Algorithm::cmaes, R"({"force_bounds": 1})"), Catch::Contains("algorithm_config.force_bounds = 1 is not true or false"));
  CHECK_THAT(refused(sw::Algorithm::cmaes, "[1]"), Catch::Contains("algorithm_config is not the text of a JSON object"));
  CHECK_THAT(refused(sw::Algorithm::cmaes, "{}", 4), Catch::Contains("particles = 4 is below cmaes's minimum population of 5"));
  CHECK_THAT(refused(sw::Algorithm::sade, "{}", 6), Catch::Contains("particles = 6"));
  CHECK_THAT(refused(sw::Algorithm::clpso, R"({"sigma0": 0.3})"), Catch::Contains("clpso takes no algorithm_config"));
  CHECK(refused(sw::Algorithm::cmaes, R"({"sigma0": 0.3, "cmu": -1, "force_bounds": false})") == "(accepted)");
  CHECK(refused(sw::Algorithm::clpso, "{}") == "(accepted)");
  // the resolved settings carry every default
  const auto resolved = sw::resolved_settings(setup(sw::Algorithm::pso_gen, "sphere", 3, 10, 5, R"({"omega": 0.5})"));
  CHECK_THAT(resolved, Catch::Contains("\"omega\":0.5") && Catch::Contains("\"neighb_param\":4"));
  // a generational algorithm is not for Runner, CLPSO not for GenerationRunner
  const auto bench = sw::make_benchmark("sphere", 3);
  CHECK_THROWS_WITH(sw::Runner(setup(sw::Algorithm::cmaes, "sphere", 3, 10, 5), sw::serial_evaluator(bench.function)),
                    Catch::Contains("cmaes is generational"));
  CHECK_THROWS_WITH(sw::GenerationRunner(setup(sw::Algorithm::clpso, "sphere", 3, 10, 5), sw::serial_evaluator(bench.function)),
                    Catch::Contains("clpso is not generational"));
}
