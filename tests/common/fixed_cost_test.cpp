#include "common/cluster/fixed_cost.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "common/cluster/client.hpp"
#include "common/cluster/messaging.hpp"
#include "common/swarm/benchmarks.hpp"

using namespace gs;
using std::chrono::microseconds;

TEST_CASE("a sleep: name gives its cost in every unit and its benchmark", "[unit][cluster]") {
  CHECK_FALSE(cluster::parse_fixed_cost("sphere"));
  CHECK_FALSE(cluster::parse_fixed_cost("walk_forward"));
  const auto a = cluster::parse_fixed_cost("sleep:50ms");
  REQUIRE(a);
  CHECK(a->cost == microseconds(50000));
  CHECK(a->benchmark == "sphere");
  CHECK(cluster::parse_fixed_cost("sleep:0.25s")->cost == microseconds(250000));
  CHECK(cluster::parse_fixed_cost("sleep:750us")->cost == microseconds(750));
  CHECK(cluster::parse_fixed_cost("sleep:0ms")->cost == microseconds(0));
  const auto b = cluster::parse_fixed_cost("sleep:2.5ms:rastrigin");
  REQUIRE(b);
  CHECK(b->cost == microseconds(2500));
  CHECK(b->benchmark == "rastrigin");
  CHECK(cluster::benchmark_of("sleep:2.5ms:rastrigin") == "rastrigin");
  CHECK(cluster::benchmark_of("sleep:1s") == "sphere");
  CHECK(cluster::benchmark_of("ackley") == "ackley");
}

TEST_CASE("a malformed sleep: name is refused with the name and what is wrong", "[unit][cluster]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(cluster::parse_fixed_cost("sleep:"), Contains("'sleep:'") && Contains("not a number"));
  CHECK_THROWS_WITH(cluster::parse_fixed_cost("sleep:50"), Contains("no unit"));
  CHECK_THROWS_WITH(cluster::parse_fixed_cost("sleep:50min"), Contains("unknown unit 'min'"));
  CHECK_THROWS_WITH(cluster::parse_fixed_cost("sleep:-3ms"), Contains("negative"));
  CHECK_THROWS_WITH(cluster::parse_fixed_cost("sleep:2h"), Contains("unknown unit 'h'"));
  CHECK_THROWS_WITH(cluster::parse_fixed_cost("sleep:3601s"), Contains("over one hour"));
  CHECK_THROWS_WITH(cluster::parse_fixed_cost("sleep:5ms:"), Contains("empty benchmark"));
}

TEST_CASE("the clients' sleep: objective waits its cost and returns the benchmark's value", "[unit][cluster]") {
  auto p = swarm::with_variant(swarm::default_params(swarm::Algorithm::clpso), swarm::Variant::code);
  swarm::apply_ranges(p, swarm::make_benchmark("sphere", 3));
  // the params message of a run on `objective`
  auto run = [&p](const char* objective) { return proto::Params{p, std::nullopt, objective}; };
  const auto f = cluster::benchmark_objective_factory()(run("sleep:20ms"));
  const std::vector<double> x = {1.0, -2.0, 3.0};  // sphere: 1 + 4 + 9
  const auto start = std::chrono::steady_clock::now();
  const double v = f(x);
  const auto spent = std::chrono::steady_clock::now() - start;
  CHECK(v == 14.0);
  CHECK(spent >= std::chrono::milliseconds(20));  // sleep_for waits at least that long

  const auto g = cluster::benchmark_objective_factory()(run("sleep:0ms:rastrigin"));
  const std::vector<double> zero = {0.0, 0.0, 0.0};
  CHECK(g(zero) == 0.0);
  CHECK(g(x) == Approx(swarm::make_benchmark("rastrigin", 3)(x)));
  CHECK_THROWS_AS(cluster::benchmark_objective_factory()(run("sleep:1ms:nonesuch")), std::invalid_argument);
}
