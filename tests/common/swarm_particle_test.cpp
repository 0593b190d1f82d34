#include "common/swarm/particle.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <set>
#include <vector>

namespace sw = gs::swarm;

namespace {

// the default settings (the released code's variant) in a box of `range` either way
sw::Params box(int dim, int particles, double range = 10.0) {
  sw::Params p;
  p.particles = particles;
  p.lower.assign(static_cast<std::size_t>(dim), -range);
  p.upper.assign(static_cast<std::size_t>(dim), range);
  p.max_iterations = 100;
  return p;
}

// a LocalPool of k entries, all at `x`, with the given fitness values
sw::LocalPool pool_at(std::span<const double> x, std::vector<double> fitness) {
  sw::LocalPool pool;
  for (double f : fitness) pool.push_back({std::vector<double>(x.begin(), x.end()), f});
  return pool;
}

}  // namespace

TEST_CASE("a particle starts in the initialisation range from its own stream", "[unit][particle]") {
  sw::Params p = box(50, 40);
  p.init_lower.assign(50, -2.0);
  p.init_upper.assign(50, 1.0);
  p.seed = 11;
  const sw::Particle a(p, {0, 3});
  for (std::size_t d = 0; d < 50; ++d) {
    CHECK(a.position()[d] >= -2.0);
    CHECK(a.position()[d] < 1.0);
    CHECK(std::abs(a.velocity()[d]) <= 0.2 * 20.0);
  }
  CHECK(a.pbest().fitness == std::numeric_limits<double>::infinity());
  // the same (seed, swarm, index) gives the same particle, whatever the swarm sizes
  sw::Params bigger = p;
  bigger.particles = 7;
  bigger.swarms = 3;
  const sw::Particle b(bigger, {0, 3});
  CHECK(std::vector<double>(a.position().begin(), a.position().end()) ==
        std::vector<double>(b.position().begin(), b.position().end()));
  // another index, swarm or seed gives another stream
  const sw::Particle c(bigger, {1, 3});
  const sw::Particle e(bigger, {0, 4});
  p.seed = 12;
  const sw::Particle f(p, {0, 3});
  CHECK(c.position()[0] != a.position()[0]);
  CHECK(e.position()[0] != a.position()[0]);
  CHECK(f.position()[0] != a.position()[0]);
  CHECK_THROWS_WITH(sw::Particle(p, {0, 40}), Catch::Contains("outside 1 swarms of 40"));
}

TEST_CASE("a start position puts particle 0 of swarm 0 there, every stream as without it", "[unit][particle]") {
  sw::Params p = box(3, 4);
  p.swarms = 2;
  p.seed = 5;
  sw::Params at = p;
  at.start_position = {1.5, -2.0, 9.0};
  auto vec = [](std::span<const double> s) { return std::vector<double>(s.begin(), s.end()); };
  const sw::Particle a(at, {0, 0}), plain(p, {0, 0});
  CHECK(vec(a.position()) == at.start_position);
  CHECK(vec(a.pbest().position) == at.start_position);
  CHECK(vec(a.velocity()) == vec(plain.velocity()));  // drawn as without the start
  CHECK(vec(plain.position()) != at.start_position);
  // every other particle, of either swarm, is where it would be
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < 4; ++j) {
      if (s == 0 && j == 0) continue;
      CHECK(vec(sw::Particle(at, {s, j}).position()) == vec(sw::Particle(p, {s, j}).position()));
    }
}

TEST_CASE("record keeps the best value and counts rounds without improvement", "[unit][particle]") {
  sw::Params p = sw::with_variant(box(3, 4), sw::Variant::paper);
  sw::Particle a(p, {0, 0});
  CHECK(a.record(p, 5.0));
  CHECK(a.pbest().fitness == 5.0);
  CHECK(a.stall() == 0);
  CHECK_FALSE(a.record(p, 5.0));  // equal is no improvement
  CHECK_FALSE(a.record(p, std::nullopt));  // not evaluated
  CHECK_FALSE(a.record(p, std::nan("")));
  CHECK(a.stall() == 3);
  CHECK(a.pbest().fitness == 5.0);
  // paper variant: an improvement resets the counter
  CHECK(a.record(p, 4.0));
  CHECK(a.stall() == 0);
  // code variant: it does not
  const sw::Params code = sw::with_variant(p, sw::Variant::code);
  sw::Particle b(code, {0, 0});
  b.record(code, 5.0);
  b.record(code, 6.0);
  b.record(code, 7.0);
  CHECK(b.stall() == 2);
  CHECK(b.record(code, 1.0));
  CHECK(b.stall() == 2);
}

TEST_CASE("the exemplar of a dimension is the tournament winner among the other particles",
          "[unit][particle]") {
  // three particles: for particle 2 the others are 0 and 1, and 1 is better, so every learning
  // dimension follows 1; for particle 0 the others are 1 and 2, and again 1 wins
  const int dim = 400;
  sw::Params p = sw::with_variant(box(dim, 3), sw::Variant::paper);
  const auto seed = GENERATE(1u, 2u, 3u);
  p.seed = seed;
  for (int self : {0, 2}) {
    sw::Particle a(p, {0, self});
    a.record(p, 3.0);
    const sw::LocalPool pool = pool_at(a.position(), {5.0, 1.0, 9.0});
    a.step(p, pool, 1);
    REQUIRE(a.exemplars().size() == static_cast<std::size_t>(dim));
    int learning = 0;
    for (int f : a.exemplars()) {
      CHECK((f == self || f == 1));
      learning += f == 1 ? 1 : 0;
    }
    // Pc_3 = 0.5 and Pc_1 = 0.05 (Eq. 10): binomial counts far inside these bounds
    INFO("particle " << self << ", seed " << seed << ", learning dimensions " << learning);
    if (self == 2) CHECK((learning > 140 && learning < 260));
    if (self == 0) CHECK((learning >= 1 && learning < 50));
  }
}

TEST_CASE("the released code's tournament may draw the particle itself", "[unit][particle]") {
  // particle 2 is the worst; among any two of {0, 1, 2} particle 0 wins the draws {0, 0} and
  // {0, 2}, which the paper's tournament of two different others never makes
  const int dim = 400;
  const sw::Params p = sw::with_variant(box(dim, 3), sw::Variant::code);
  sw::Particle a(p, {0, 2});
  a.record(p, 9.0);
  a.step(p, pool_at(a.position(), {5.0, 1.0, 9.0}), 1);
  int zero = 0;
  for (int f : a.exemplars()) zero += f == 0 ? 1 : 0;
  // Pc_3 = 0.5 and P(0 wins) = 3/9: about 67 of 400
  CHECK((zero > 25 && zero < 120));
}

TEST_CASE("a particle whose dimensions all chose itself learns one dimension from another",
          "[unit][particle]") {
  // one dimension and Pc_1 = 0.05 (paper): mostly no tournament, then the fallback picks another
  // particle
  sw::Params p = sw::with_variant(box(1, 5), sw::Variant::paper);
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    p.seed = seed;
    sw::Particle a(p, {0, 0});
    a.record(p, 1.0);
    a.step(p, pool_at(a.position(), {1.0, 2.0, 3.0, 4.0, 5.0}), 1);
    INFO("seed " << seed);
    CHECK(a.exemplars()[0] != 0);
  }
}

TEST_CASE("exemplars are redrawn once the counter reaches the refreshing gap", "[unit][particle]") {
  sw::Params p = sw::with_variant(box(5, 4), sw::Variant::paper);
  p.refresh_gap = 3;
  sw::Particle a(p, {0, 1});
  a.record(p, 2.0);
  const sw::LocalPool pool = pool_at(a.position(), {1.0, 2.0, 3.0, 4.0});
  a.step(p, pool, 1);
  CHECK(a.exemplar_draws() == 1);
  // two rounds without improvement: not yet
  a.record(p, std::nullopt);
  a.record(p, 10.0);
  a.step(p, pool, 2);
  CHECK(a.exemplar_draws() == 1);
  CHECK(a.stall() == 2);
  // the third: redrawn, counter reset
  a.record(p, 10.0);
  CHECK(a.stall() == 3);
  a.step(p, pool, 3);
  CHECK(a.exemplar_draws() == 2);
  CHECK(a.stall() == 0);
  // an improvement in between restarts the count (paper variant)
  a.record(p, 10.0);
  a.record(p, 10.0);
  a.record(p, -1.0);
  a.record(p, 10.0);
  a.step(p, pool, 4);
  CHECK(a.exemplar_draws() == 2);
}

TEST_CASE("the velocity update follows w V + c1 r (pbest_f(d) - X) with the clamp",
          "[unit][particle]") {
  const int dim = 6;
  sw::Params p = box(dim, 2);  // Vmax = 0.2 * 20 = 4
  sw::Particle a(p, {0, 1});
  a.record(p, 1.0);
  const std::vector<double> x0(a.position().begin(), a.position().end());
  const std::vector<double> v0(a.velocity().begin(), a.velocity().end());
  const double w = 0.9 - 0.7 * 25.0 / 100.0;  // move 25 of 100, w 0.9 -> 0.2 (code variant)

  SECTION("every exemplar at X: the move is the inertia term alone") {
    a.step(p, pool_at(x0, {1.0, 1.0}), 25);
    for (std::size_t d = 0; d < dim; ++d) {
      CHECK(a.velocity()[d] == w * v0[d]);
      CHECK(a.position()[d] == x0[d] + w * v0[d]);
    }
  }
  SECTION("exemplars 0.5 ahead: the pull lies between 0 and c1 * 0.5") {
    std::vector<double> ahead = x0;
    for (double& v : ahead) v += 0.5;
    a.step(p, pool_at(ahead, {1.0, 1.0}), 25);
    for (std::size_t d = 0; d < dim; ++d) {
      const double pull = a.velocity()[d] - w * v0[d];
      CHECK(pull >= -1e-15);
      CHECK(pull < 1.49445 * 0.5 + 1e-12);
    }
  }
  SECTION("exemplars far away: the velocity is clamped to Vmax") {
    std::vector<double> far = x0;
    for (double& v : far) v += 1000.0;
    a.step(p, pool_at(far, {1.0, 1.0}), 25);
    int clamped = 0;
    for (std::size_t d = 0; d < dim; ++d) {
      CHECK(a.velocity()[d] <= 4.0);
      clamped += a.velocity()[d] == 4.0 ? 1 : 0;
    }
    CHECK(clamped >= dim - 1);
  }
  SECTION("plain PSO: the pbest and lbest terms, the lbest being the pool's best") {
    sw::Params pso = sw::default_params(sw::Algorithm::pso);
    pso.particles = 2;
    pso.lower = p.lower;
    pso.upper = p.upper;
    pso.max_iterations = 100;
    sw::Particle b(pso, {0, 1});
    b.record(pso, 1.0);
    const std::vector<double> xb(b.position().begin(), b.position().end());
    const std::vector<double> vb(b.velocity().begin(), b.velocity().end());
    // own entry at X, the other (better) 0.5 behind: only the c2 term pulls, backwards
    sw::LocalPool pool = pool_at(xb, {0.5, 1.0});
    for (double& v : pool[0].position) v -= 0.5;
    b.step(pso, pool, 25);
    const double w_pso = 0.9 - 0.5 * 25.0 / 100.0;  // PSO-w: 0.9 -> 0.4
    for (std::size_t d = 0; d < dim; ++d) {
      const double pull = b.velocity()[d] - w_pso * vb[d];
      CHECK(pull <= 1e-15);
      CHECK(pull > -1.49445 * 0.5 - 1e-12);
    }
    CHECK(b.exemplars().empty());
  }
}

TEST_CASE("a particle outside the search range is flagged and keeps its pbest", "[unit][particle]") {
  sw::Params p = box(2, 2, 1.0);
  sw::Particle a(p, {0, 0});
  CHECK(a.in_range(p));
  a.record(p, 0.5);
  const std::vector<double> best = a.pbest().position;
  // exemplars far outside pull the particle out of the box
  std::vector<double> out{50.0, 50.0};
  for (int t = 1; t <= 20 && a.in_range(p); ++t) {
    a.step(p, pool_at(out, {0.9, 0.9}), t);
    if (!a.in_range(p)) a.record(p, std::nullopt);
  }
  CHECK_FALSE(a.in_range(p));
  CHECK(a.pbest().position == best);
  CHECK(a.pbest().fitness == 0.5);
  CHECK(a.stall() >= 1);
}

TEST_CASE("boundary clamp: a coordinate that leaves the box lands on its bound with velocity 0",
          "[unit][particle]") {
  sw::Params p = box(3, 2, 1.0);
  p.boundary = sw::Boundary::clamp;
  sw::Params skip = p;
  skip.boundary = sw::Boundary::skip;
  sw::Particle a(p, {0, 0});
  sw::Particle b(skip, {0, 0});  // the same stream: the same start, exemplars and draws
  a.record(p, 0.5);
  b.record(skip, 0.5);
  // exemplars far beyond the upper bound of dimension 0: moves of up to Vmax = 0.4 toward 50
  // take it across the bound within a few moves
  std::vector<double> pull(a.position().begin(), a.position().end());
  pull[0] = 50.0;
  bool crossed = false;
  for (int t = 1; t <= 20 && !crossed; ++t) {
    const double x1 = a.position()[1];
    b.step(skip, pool_at(pull, {0.9, 0.9}), t);
    a.step(p, pool_at(pull, {0.9, 0.9}), t);
    if (!b.in_range(skip)) {
      crossed = true;
      // where skip leaves it outside, clamp puts it on the bound and stops it there
      CHECK(b.position()[0] > 1.0);
      CHECK(a.position()[0] == 1.0);
      CHECK(a.velocity()[0] == 0.0);
      CHECK(a.in_range(p));
      // the other dimensions move as under skip
      CHECK(a.position()[1] == b.position()[1]);
      CHECK(a.velocity()[1] == b.velocity()[1]);
      CHECK(a.position()[1] == x1 + a.velocity()[1]);
    } else {
      CHECK(a.position()[0] == b.position()[0]);
    }
    a.record(p, 0.9);
    b.record(skip, b.in_range(skip) ? std::optional<double>(0.9) : std::nullopt);
  }
  CHECK(crossed);
}

TEST_CASE("boundary names: skip and clamp, anything else refused by name", "[unit][particle]") {
  CHECK(sw::parse_boundary("skip") == sw::Boundary::skip);
  CHECK(sw::parse_boundary("clamp") == sw::Boundary::clamp);
  CHECK(sw::to_string(sw::Boundary::clamp) == "clamp");
  CHECK(sw::Params{}.boundary == sw::Boundary::skip);
  CHECK_THROWS_WITH(sw::parse_boundary("reflect"), "boundary 'reflect' is not one of skip, clamp");
}

TEST_CASE("a migrant gBest in the particle's own pool entry becomes its pbest", "[unit][particle]") {
  sw::Params p = box(3, 3);
  sw::Particle a(p, {0, 2});
  a.record(p, 4.0);
  sw::LocalPool pool = pool_at(a.position(), {3.0, 5.0, 4.0});
  pool[2] = {{0.25, 0.5, 0.75}, 0.125};
  const int stall = a.stall();
  a.step(p, pool, 1);
  CHECK(a.pbest().fitness == 0.125);
  CHECK(a.pbest().position == std::vector<double>{0.25, 0.5, 0.75});
  CHECK(a.stall() == stall);
  // with adopt_migrant off the particle keeps its own
  p.adopt_migrant = false;
  sw::Particle b(p, {0, 2});
  b.record(p, 4.0);
  b.step(p, pool, 1);
  CHECK(b.pbest().fitness == 4.0);
}

TEST_CASE("a LocalPool of the wrong shape is rejected", "[unit][particle]") {
  sw::Params p = box(3, 3);
  sw::Particle a(p, {0, 0});
  a.record(p, 1.0);
  CHECK_THROWS_WITH(a.step(p, pool_at(a.position(), {1.0, 2.0}), 1), Catch::Contains("2 entries"));
  sw::LocalPool bad = pool_at(a.position(), {1.0, 2.0, 3.0});
  bad[1].position.pop_back();
  CHECK_THROWS_WITH(a.step(p, bad, 1), Catch::Contains("entry 1 has 2 coordinates"));
  CHECK(sw::best_index({{{0.0}, 3.0}, {{0.0}, 1.0}, {{0.0}, 1.0}}) == 1);
  CHECK_THROWS(sw::best_index({}));
}
