// CLPSO against the published 30-D results (Liang et al. 2006, Table IV: ps = 40, 200 000
// evaluations). The default suite runs a few seeds; the [long] suite runs 30 and prints
// mean and std beside the published numbers.
#include "common/swarm/runner.hpp"

#include "common/swarm/benchmarks.hpp"
#include "common/swarm/published.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace sw = gs::swarm;

namespace {

struct Summary {
  double mean = 0.0;
  double std = 0.0;
};

// mean and sample std of the best fitness over seeds 1..seeds
Summary run_seeds(const sw::Params& base, const std::string& function, int seeds) {
  const sw::Benchmark b = sw::make_benchmark(function, 30);
  std::vector<double> best;
  for (int s = 1; s <= seeds; ++s) {
    sw::Params p = base;
    p.max_evaluations = 200000;
    p.seed = static_cast<std::uint64_t>(s);
    sw::apply_ranges(p, b);
    sw::Runner runner(p, sw::serial_evaluator(b.function));
    best.push_back(runner.run().best.fitness);
  }
  Summary r;
  for (double v : best) r.mean += v;
  r.mean /= seeds;
  for (double v : best) r.std += (v - r.mean) * (v - r.mean);
  r.std = seeds > 1 ? std::sqrt(r.std / (seeds - 1)) : 0.0;
  return r;
}

const sw::PublishedResult& published(const std::string& function) {
  for (const auto& r : sw::published_table_iv)
    if (r.function == function) return r;
  throw std::invalid_argument(function);
}

// NOTE: Schwefel is 418.98... * 30 minus a sum near 12569.5, whose double spacing is 1.8e-12:
// the published 1.27e-12 is that floor, so any mean at or below 1e-11 has reproduced it.
constexpr double schwefel_floor = 1e-11;

// the published order of magnitude, within `orders` either way (Schwefel: at its floor)
void check_order(const std::string& function, const Summary& ours, double orders) {
  const double pub = published(function).clpso_mean;
  INFO(function << ": ours " << ours.mean << ", published " << pub);
  if (function == "schwefel") {
    CHECK(ours.mean <= schwefel_floor);
  } else {
    CHECK(ours.mean > 0.0);
    CHECK(std::abs(std::log10(ours.mean) - std::log10(pub)) <= orders);
  }
}

const sw::Params paper_variant =
    sw::with_variant(sw::default_params(sw::Algorithm::clpso), sw::Variant::paper);
const sw::Params code_variant =
    sw::with_variant(sw::default_params(sw::Algorithm::clpso), sw::Variant::code);

}  // namespace

// NOTE: measured over 30 seeds (the [long] case below): the released-code variant reproduces
// Rastrigin and Schwefel and converges on Sphere five orders of magnitude further than the
// published mean; the paper-text variant reproduces Sphere only.
TEST_CASE("the released-code variant reproduces Table IV on 30-D Rastrigin and Schwefel",
          "[bench][clpso]") {
  const std::string function = GENERATE("rastrigin", "schwefel");
  check_order(function, run_seeds(code_variant, function, 3), 1.5);
}

TEST_CASE("on 30-D Sphere the paper-text variant is at the published order, the code variant below it",
          "[bench][clpso]") {
  check_order("sphere", run_seeds(paper_variant, "sphere", 3), 1.5);
  const Summary code = run_seeds(code_variant, "sphere", 3);
  INFO("code variant " << code.mean);
  CHECK(code.mean < published("sphere").clpso_mean);
  CHECK(code.mean > 0.0);
}

// NOTE: with a rotation in every plane by any angle (the generator before the released code's)
// the same 3 seeds gave a mean of 92, far outside these bounds; see rotation_matrix.
TEST_CASE("the released code's rotation reproduces Table IV on 30-D rotated Rastrigin", "[bench][clpso]") {
  // the published mean within 3 standard errors of a 3-seed mean, from the published std
  const auto& pub = published("rot_rastrigin");
  const Summary ours = run_seeds(code_variant, "rot_rastrigin", 3);
  const double bound = 3.0 * pub.clpso_std / std::sqrt(3.0);
  INFO("ours " << ours.mean << " +- " << ours.std << ", published " << pub.clpso_mean << " +- " << pub.clpso_std);
  CHECK(std::abs(ours.mean - pub.clpso_mean) < bound);
}

TEST_CASE("plain PSO is clearly worse than CLPSO on 30-D Rastrigin", "[bench][clpso]") {
  const Summary pso = run_seeds(sw::default_params(sw::Algorithm::pso), "rastrigin", 3);
  const Summary clpso = run_seeds(code_variant, "rastrigin", 3);
  INFO("PSO " << pso.mean << ", CLPSO " << clpso.mean);
  CHECK(pso.mean > 10.0);
  CHECK(pso.mean > 1e6 * clpso.mean);
}

TEST_CASE("30 seeds of both CLPSO variants and plain PSO beside Table IV", "[long][clpso]") {
  const std::string function = GENERATE("sphere", "rastrigin", "schwefel");
  const auto& pub = published(function);
  const Summary paper = run_seeds(paper_variant, function, 30);
  const Summary code = run_seeds(code_variant, function, 30);
  const Summary pso = run_seeds(sw::default_params(sw::Algorithm::pso), function, 30);
  std::printf("%-10s published CLPSO %.2e +- %.2e | paper variant %.2e +- %.2e | code variant "
              "%.2e +- %.2e | plain PSO %.2e +- %.2e | published PSO-w %.2e +- %.2e\n",
              function.c_str(), pub.clpso_mean, pub.clpso_std, paper.mean, paper.std, code.mean,
              code.std, pso.mean, pso.std, pub.psow_mean, pub.psow_std);
  if (function == "sphere") {
    check_order(function, paper, 1.5);
    CHECK(code.mean < pub.clpso_mean);
  } else {
    check_order(function, code, 1.5);
  }
  if (function == "rastrigin") CHECK(pso.mean > 1e6 * code.mean);
}
