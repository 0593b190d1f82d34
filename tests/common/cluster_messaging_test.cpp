#include "common/cluster/messaging.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>

#include "common/swarm/benchmarks.hpp"

using namespace gs;

TEST_CASE("every swarm parameter survives the params message and JSON", "[unit][cluster]") {
  // the paper variant: every setting differs from the defaults, so a field lost on the wire shows
  auto p = swarm::with_variant(swarm::default_params(swarm::Algorithm::pso), swarm::Variant::paper);
  swarm::apply_ranges(p, swarm::make_benchmark("sphere", 4));
  p.swarms = 3;
  p.particles = 7;
  p.migration_period = 4;
  p.c2 = 0.3;
  p.vmax_fraction = 0.17;
  p.adopt_migrant = false;
  p.seed = 123456789123ull;
  p.max_iterations = 50;
  p.max_evaluations = 999;
  p.target_fitness = 1e-3;
  proto::Params w;
  w.swarm = p;
  w.objective = "sphere";
  w.objective_config = R"({"rotation_seed":3})";
  w.wall_seconds = 12.5;
  const std::string text = proto::to_json(proto::ClusterMessage{proto::kClusterProtocolVersion, "t", w});
  auto back = proto::parse_cluster_message(text);
  REQUIRE(back.ok());
  const swarm::Params q = std::get<proto::Params>(back.value().body).swarm;
  CHECK(q == p);
  CHECK(q.algorithm == p.algorithm);
  CHECK(q.swarms == p.swarms);
  CHECK(q.particles == p.particles);
  CHECK(q.migration_period == p.migration_period);
  CHECK(q.refresh_gap == p.refresh_gap);
  CHECK(q.reset_on_improvement == p.reset_on_improvement);
  CHECK(q.w0 == p.w0);
  CHECK(q.w1 == p.w1);
  CHECK(q.c1 == p.c1);
  CHECK(q.c2 == p.c2);
  CHECK(q.vmax_fraction == p.vmax_fraction);
  CHECK(q.pc_formula == p.pc_formula);
  CHECK(q.tournament_excludes_self == p.tournament_excludes_self);
  CHECK(q.adopt_migrant == p.adopt_migrant);
  CHECK(q.lower == p.lower);
  CHECK(q.upper == p.upper);
  CHECK(q.init_lower == p.init_lower);
  CHECK(q.init_upper == p.init_upper);
  CHECK(q.seed == p.seed);
  CHECK(q.max_iterations == p.max_iterations);
  CHECK(q.max_evaluations == p.max_evaluations);
  CHECK(q.target_fitness == p.target_fitness);
  // the same particle on both sides of the wire
  const swarm::Particle a(p, {2, 5}), b(q, {2, 5});
  CHECK(std::vector<double>(a.position().begin(), a.position().end()) ==
        std::vector<double>(b.position().begin(), b.position().end()));
}

TEST_CASE("a generational algorithm and its settings survive the wire form", "[unit][cluster]") {
  auto p = swarm::default_params(swarm::Algorithm::sade);
  p.algorithm_config = R"({"variant":7})";
  p.max_iterations = 10;
  swarm::apply_ranges(p, swarm::make_benchmark("ackley", 3));
  proto::Params w;
  w.swarm = p;
  w.objective = "ackley";
  const std::string text = proto::to_json(proto::ClusterMessage{proto::kClusterProtocolVersion, "t", w});
  auto back = proto::parse_cluster_message(text);
  REQUIRE(back.ok());
  CHECK_THAT(text, Catch::Contains(R"("algorithm":"sade")"));
  const swarm::Params q = std::get<proto::Params>(back.value().body).swarm;
  CHECK(q.algorithm == swarm::Algorithm::sade);
  CHECK(q.algorithm_config == R"({"variant":7})");
}

TEST_CASE("the token comes from the flag, else the environment, else it is an error", "[unit][cluster]") {
  ::unsetenv(cluster::kTokenVariable);
  CHECK_THROWS_WITH(cluster::resolve_token(""), Catch::Contains("GAITSWARM_TOKEN"));
  ::setenv(cluster::kTokenVariable, "from-env", 1);
  CHECK(cluster::resolve_token("") == "from-env");
  CHECK(cluster::resolve_token("flag") == "flag");
  ::unsetenv(cluster::kTokenVariable);
}

TEST_CASE("a rejoined particle restarts at rest from the held pbest", "[unit][cluster]") {
  auto p = swarm::default_params(swarm::Algorithm::clpso);
  swarm::apply_ranges(p, swarm::make_benchmark("sphere", 3));
  p.particles = 4;
  p.max_iterations = 10;
  swarm::Particle x(p, {0, 1});
  const swarm::PoolEntry held{{1.0, -2.0, 3.0}, 14.0};
  x.rejoin(held);
  CHECK(x.pbest().fitness == 14.0);
  CHECK(std::vector<double>(x.position().begin(), x.position().end()) == held.position);
  for (double v : x.velocity()) CHECK(v == 0.0);
  CHECK_THROWS_AS(x.rejoin(swarm::PoolEntry{{1.0}, 1.0}), std::invalid_argument);
  // it moves on from there with the pool
  swarm::LocalPool pool(4, held);
  x.step(p, pool, 5);
  CHECK(x.exemplar_draws() == 1);
}
