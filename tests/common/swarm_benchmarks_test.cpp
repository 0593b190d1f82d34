#include "common/swarm/benchmarks.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

namespace sw = gs::swarm;

TEST_CASE("every benchmark is zero at its known minimiser", "[unit][benchmarks]") {
  const auto name = GENERATE(from_range(sw::benchmark_names()));
  const int dim = GENERATE(2, 10, 30);
  const sw::Benchmark b = sw::make_benchmark(name, dim);
  INFO(name << " in " << dim << " dimensions");
  REQUIRE(b.optimum.size() == static_cast<std::size_t>(dim));
  CHECK(b(b.optimum) == Approx(0.0).margin(1e-9));
  // and strictly positive a little away from it
  std::vector<double> off = b.optimum;
  off[0] += 0.01;
  CHECK(b(off) > 1e-9);
}

TEST_CASE("the benchmarks give hand-worked values", "[unit][benchmarks]") {
  const std::vector<double> x{1.0, -0.5, 2.0};
  CHECK(sw::sphere(x) == 5.25);
  // 100 (1 + 0.5)^2 + 0 + 100 (0.25 - 2)^2 + 1.5^2
  CHECK(sw::rosenbrock(x) == Approx(533.5).epsilon(1e-15));
  CHECK(sw::ackley(x) == Approx(5.972029779887098).epsilon(1e-12));
  CHECK(sw::griewank(x) == Approx(0.7964339258546183).epsilon(1e-12));
  CHECK(sw::weierstrass(std::vector<double>{0.1, -0.2}) == Approx(3.25464174473905).epsilon(1e-12));
  // integer points of rastrigin: each coordinate adds x^2
  CHECK(sw::rastrigin(std::vector<double>{1.0, -2.0}) == Approx(5.0).epsilon(1e-14));
  CHECK(sw::rastrigin(std::vector<double>{0.5, -1.2, 0.3}) == Approx(41.78).epsilon(1e-12));
  // noncontinuous: 0.5 -> 0.5, -1.2 -> -1.0, 0.3 stays
  CHECK(sw::noncont_rastrigin(std::vector<double>{0.5, -1.2, 0.3}) ==
        Approx(34.430169943749476).epsilon(1e-12));
  CHECK(sw::noncont_rastrigin(std::vector<double>{-1.2}) == Approx(1.0).epsilon(1e-14));
  CHECK(sw::schwefel(std::vector<double>{100.0, -300.0}) == Approx(592.6292880123829).epsilon(1e-12));
  CHECK(sw::schwefel(std::vector<double>{0.0}) == Approx(418.9828872724338).epsilon(1e-15));
}

TEST_CASE("the benchmarks carry the published search and initialisation ranges", "[unit][benchmarks]") {
  struct Range {
    const char* name;
    double range, init_lo, init_hi;
  };
  const auto r = GENERATE(Range{"sphere", 100, -100, 50}, Range{"rosenbrock", 2.048, -2.048, 2.048},
                          Range{"ackley", 32.768, -32.768, 16}, Range{"griewank", 600, -600, 200},
                          Range{"weierstrass", 0.5, -0.5, 0.2}, Range{"rastrigin", 5.12, -5.12, 2},
                          Range{"noncont_rastrigin", 5.12, -5.12, 2},
                          Range{"schwefel", 500, -500, 500}, Range{"rot_rastrigin", 5.12, -5.12, 2},
                          Range{"rot_ackley", 32.768, -32.768, 16});
  const sw::Benchmark b = sw::make_benchmark(r.name, 30);
  INFO(r.name);
  CHECK(b.lower == -r.range);
  CHECK(b.upper == r.range);
  CHECK(b.init_lower == r.init_lo);
  CHECK(b.init_upper == r.init_hi);
  sw::Params p;
  sw::apply_ranges(p, b);
  CHECK(p.dimension() == 30);
  CHECK(p.init_upper.at(29) == r.init_hi);
}

TEST_CASE("the rotation matrix is orthogonal, seeded and not trivial", "[unit][benchmarks]") {
  const int dim = GENERATE(2, 10, 30);
  const Eigen::MatrixXd m = sw::rotation_matrix(dim, 7);
  INFO("dimension " << dim);
  CHECK((m * m.transpose() - Eigen::MatrixXd::Identity(dim, dim)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(std::abs(std::abs(m.determinant()) - 1.0) < 1e-10);
  CHECK((m - Eigen::MatrixXd::Identity(dim, dim)).cwiseAbs().maxCoeff() > 0.1);
  CHECK(sw::rotation_matrix(dim, 7) == m);
  CHECK(sw::rotation_matrix(dim, 8) != m);
}

TEST_CASE("a rotated function is the base function of M x", "[unit][benchmarks]") {
  const int dim = 10;
  const Eigen::MatrixXd m = sw::rotation_matrix(dim, 2006);
  Eigen::VectorXd x(dim);
  for (int d = 0; d < dim; ++d) x[d] = 0.3 * d - 1.1;
  const Eigen::VectorXd y = m * x;
  const std::vector<double> xs(x.data(), x.data() + dim);
  const std::vector<double> ys(y.data(), y.data() + dim);
  CHECK(sw::make_benchmark("rot_rastrigin", dim)(xs) == Approx(sw::rastrigin(ys)).epsilon(1e-14));
  CHECK(sw::make_benchmark("rot_ackley", dim)(xs) == Approx(sw::ackley(ys)).epsilon(1e-14));
  // the rotation changes the value: the function is not separable any more
  CHECK(sw::make_benchmark("rot_rastrigin", dim)(xs) != Approx(sw::rastrigin(xs)).epsilon(1e-6));
  // a different rotation seed gives a different problem
  CHECK(sw::make_benchmark("rot_rastrigin", dim, 1)(xs) !=
        Approx(sw::make_benchmark("rot_rastrigin", dim, 2)(xs)).epsilon(1e-6));
}

TEST_CASE("unknown benchmarks and bad dimensions are rejected by name", "[unit][benchmarks]") {
  CHECK_THROWS_WITH(sw::make_benchmark("sphere2", 3), Catch::Contains("'sphere2'") && Catch::Contains("rastrigin"));
  CHECK_THROWS_WITH(sw::make_benchmark("rot_schwefel", 3), Catch::Contains("'rot_schwefel'"));
  CHECK_THROWS_WITH(sw::make_benchmark("rosenbrock", 1), Catch::Contains("dimension 1"));
  CHECK_THROWS_WITH(sw::make_benchmark("sphere", 0), Catch::Contains("dimension 0"));
}
