#include "common/swarm/runner.hpp"

#include "common/swarm/benchmarks.hpp"
#include "common/swarm/exchange.hpp"

#include <catch2/catch.hpp>
#include <optional>
#include <vector>

namespace sw = gs::swarm;

namespace {

sw::Params setup(const sw::Benchmark& b, int swarms, int particles, std::int64_t evaluations,
                 std::uint64_t seed) {
  sw::Params p;
  p.swarms = swarms;
  p.particles = particles;
  p.max_evaluations = evaluations;
  p.seed = seed;
  p.migration_period = 4;
  sw::apply_ranges(p, b);
  return p;
}

// the best-so-far fitness of every round
std::vector<double> history(sw::Runner& runner) {
  std::vector<double> h;
  runner.run([&h](const sw::Progress& p) { h.push_back(p.best_fitness); });
  return h;
}

}  // namespace

TEST_CASE("the same seed gives the same run, bit for bit", "[unit][runner]") {
  const sw::Benchmark b = sw::make_benchmark("rastrigin", 10);
  const int swarms = GENERATE(1, 3);
  const sw::Params p = setup(b, swarms, 8, 6000, 42);
  sw::Runner r1(p, sw::serial_evaluator(b.function));
  sw::Runner r2(p, sw::serial_evaluator(b.function));
  const std::vector<double> h1 = history(r1);
  const std::vector<double> h2 = history(r2);
  INFO(swarms << " swarms");
  CHECK(h1 == h2);
  CHECK(r1.best().position == r2.best().position);
  CHECK(r1.best().fitness == r2.best().fitness);
  CHECK(r1.evaluations() == r2.evaluations());
  // and another seed gives another run
  sw::Params q = p;
  q.seed = 43;
  sw::Runner r3(q, sw::serial_evaluator(b.function));
  r3.run();
  CHECK(r3.best().position != r1.best().position);
}

TEST_CASE("out-of-range particles are not evaluated, and every evaluation is counted",
          "[unit][runner]") {
  // Schwefel's minimiser lies near the bound, so particles often fly out of the box
  const sw::Benchmark b = sw::make_benchmark("schwefel", 10);
  const sw::Params p = setup(b, 2, 10, 0, 5);
  sw::Params q = p;
  q.max_iterations = 300;
  std::int64_t counted = 0;
  bool outside = false;
  sw::Runner runner(q, [&](const std::vector<std::vector<double>>& xs) {
    std::vector<double> f;
    for (const auto& x : xs) {
      ++counted;
      for (std::size_t d = 0; d < x.size(); ++d)
        if (x[d] < q.lower[d] || x[d] > q.upper[d]) outside = true;
      f.push_back(b(x));
    }
    return f;
  });
  // round by round, the particles found outside the box by the test are the runner's count
  std::int64_t recounted = 0;
  while (!runner.done()) {
    runner.advance();
    for (int s = 0; s < 2; ++s)
      for (const auto& particle : runner.particles(s)) {
        bool in = true;
        for (std::size_t d = 0; d < particle.position().size(); ++d)
          in = in && particle.position()[d] >= q.lower[d] && particle.position()[d] <= q.upper[d];
        recounted += in ? 0 : 1;
      }
    REQUIRE(runner.out_of_range() == recounted);
    CHECK(runner.progress().out_of_range == recounted);
  }
  const sw::RunResult r = runner.result();
  CHECK_FALSE(outside);
  CHECK(r.evaluations == counted);
  CHECK(r.iterations == 300);
  CHECK(r.stop == sw::StopReason::iterations);
  const std::int64_t all = (r.iterations + 1) * 2 * 10;
  INFO(counted << " of " << all << " positions evaluated");
  CHECK(counted < all);
  CHECK(counted > all / 2);
  // every position is either evaluated or counted out of range
  CHECK(r.out_of_range == all - counted);
  CHECK(r.out_of_range == recounted);
}

TEST_CASE("the n-swarm exchange brings gBest into every LocalPool and gBest never gets worse",
          "[unit][runner]") {
  const sw::Benchmark b = sw::make_benchmark("rastrigin", 10);
  sw::Params p = setup(b, 3, 6, 0, 9);
  p.max_iterations = 400;
  sw::Runner runner(p, sw::serial_evaluator(b.function));
  double last_gbest = std::numeric_limits<double>::infinity();
  double last_best = std::numeric_limits<double>::infinity();
  std::int64_t migrations = 0;
  while (!runner.done()) {
    runner.advance();
    const sw::Progress& pr = runner.progress();
    CHECK(pr.best_fitness <= last_best);
    last_best = pr.best_fitness;
    // the exchange runs after rounds 3, 7, 11, ... (d = round + 1 a multiple of P = 4)
    CHECK(pr.migrated == ((pr.iteration + 1) % 4 == 0));
    if (!pr.migrated) continue;
    ++migrations;
    CHECK(pr.gbest_fitness <= last_gbest);
    last_gbest = pr.gbest_fitness;
    // gBest is the best of all pools, and every pool holds it
    CHECK(pr.gbest_fitness == runner.best().fitness);
    for (const auto& pool : runner.pools()) {
      bool holds = false;
      for (const auto& e : pool) holds = holds || (e.fitness == pr.gbest_fitness && e.position == runner.best().position);
      CHECK(holds);
    }
  }
  CHECK(migrations == 100);
  CHECK(runner.migrations() == 100);
  // the particle given gBest adopts it, so after the last round every swarm has it as a pbest
  for (int s = 0; s < 3; ++s) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : runner.particles(s)) best = std::min(best, q.pbest().fitness);
    CHECK(best <= last_gbest);
  }
}

TEST_CASE("one swarm never exchanges", "[unit][runner]") {
  const sw::Benchmark b = sw::make_benchmark("sphere", 5);
  sw::Params p = setup(b, 1, 10, 3000, 1);
  p.migration_period = 1;
  sw::Runner runner(p, sw::serial_evaluator(b.function));
  CHECK(runner.run().migrations == 0);
}

TEST_CASE("the particles, swap streams and exchange functions reproduce the runner bit for bit",
          "[unit][runner]") {
  // what the distributed master, swap programs and clients do, written with the public pieces
  const sw::Benchmark b = sw::make_benchmark("rot_rastrigin", 8);
  sw::Params p = setup(b, 2, 5, 3000, 77);
  p.migration_period = 3;
  sw::Runner runner(p, sw::serial_evaluator(b.function));
  const sw::RunResult expected = runner.run();

  // clients: one Particle each; swap programs: one stream each
  std::vector<std::vector<sw::Particle>> clients(2);
  std::vector<sw::Rng> swaps;
  for (int s = 0; s < 2; ++s) {
    for (int j = 0; j < 5; ++j) clients[s].emplace_back(p, sw::ParticleId{s, j});
    swaps.push_back(sw::swap_rng(p.seed, s));
  }
  std::vector<sw::LocalPool> pools(2, sw::LocalPool(5));
  std::int64_t evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_position;
  for (std::int64_t t = 0;; ++t) {
    // each client: move with the LocalPool it received (after round 0), evaluate when in
    // range, record, send its pbest to the swap program, which stores it in the next pool
    std::vector<sw::LocalPool> received = pools;
    for (int s = 0; s < 2; ++s) {
      for (int j = 0; j < 5; ++j) {
        sw::Particle& c = clients[s][j];
        if (t > 0) c.step(p, received[s], t);
        std::optional<double> f;
        if (c.in_range(p)) {
          f = b(c.position());
          ++evaluations;
        }
        c.record(p, f);
        pools[s][j] = c.pbest();
      }
    }
    // each swap program: every P-th round, lBest to the master, gBest back into a random entry
    if (sw::is_migration_round(p, t + 1)) {
      std::vector<sw::PoolEntry> elite;
      for (const auto& pool : pools) elite.push_back(pool[sw::best_index(pool)]);
      const sw::PoolEntry gbest = elite[sw::best_index(elite)];
      for (int s = 0; s < 2; ++s) sw::inject_migrant(pools[s], gbest, swaps[s]);
    }
    for (const auto& pool : pools) {
      const auto& l = pool[sw::best_index(pool)];
      if (l.fitness < best) best = l.fitness, best_position = l.position;
    }
    if (sw::stop_reason(p, t, evaluations, best) != sw::StopReason::none) {
      CHECK(t == expected.iterations);
      break;
    }
  }
  CHECK(evaluations == expected.evaluations);
  CHECK(best == expected.best.fitness);
  CHECK(best_position == expected.best.position);
}

TEST_CASE("the stop criteria: evaluations, iterations, target", "[unit][runner]") {
  const sw::Benchmark b = sw::make_benchmark("sphere", 5);
  SECTION("evaluations: the last round may pass the budget by less than n k") {
    const sw::Params p = setup(b, 2, 10, 1005, 3);
    sw::Runner runner(p, sw::serial_evaluator(b.function));
    const sw::RunResult r = runner.run();
    CHECK(r.stop == sw::StopReason::evaluations);
    CHECK(r.evaluations >= 1005);
    CHECK(r.evaluations < 1005 + 20);
  }
  SECTION("target") {
    sw::Params p = setup(b, 1, 10, 100000, 3);
    p.target_fitness = 1e-3;
    sw::Runner runner(p, sw::serial_evaluator(b.function));
    const sw::RunResult r = runner.run();
    CHECK(r.stop == sw::StopReason::target);
    CHECK(r.best.fitness <= 1e-3);
    CHECK(r.evaluations < 100000);
    CHECK(b(r.best.position) == r.best.fitness);
  }
  SECTION("iterations, and advancing a finished run is a logic error") {
    sw::Params p = setup(b, 1, 10, 0, 3);
    p.max_iterations = 7;
    sw::Runner runner(p, sw::serial_evaluator(b.function));
    CHECK(runner.run().iterations == 7);
    CHECK(runner.evaluations() <= 80);
    CHECK_THROWS_AS(runner.advance(), std::logic_error);
  }
}

TEST_CASE("the runner rejects bad params and a wrong evaluator", "[unit][runner]") {
  const sw::Benchmark b = sw::make_benchmark("sphere", 5);
  sw::Params p = setup(b, 1, 10, 1000, 3);
  p.particles = 1;
  CHECK_THROWS_WITH(sw::Runner(p, sw::serial_evaluator(b.function)), Catch::Contains("particles = 1"));
  p.particles = 10;
  sw::Runner runner(p, [](const std::vector<std::vector<double>>&) { return std::vector<double>{1.0}; });
  CHECK_THROWS_WITH(runner.advance(), Catch::Contains("returned 1 values for 10 positions"));
}
