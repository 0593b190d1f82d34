#include "agent/walk/tridiagonal.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <iostream>
#include <random>
#include <vector>

TEST_CASE("the Thomas solve agrees with a dense LU solve on random diagonally dominant systems", "[property][solver]") {
  constexpr unsigned seed = 4242;
  std::cout << "tridiagonal_test seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {1, 2, 3, 17, 400}) {
    const auto un = static_cast<std::size_t>(n);
    std::vector<double> sub(un), diag(un), super(un), rhs(un), work(un);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      sub[ui] = i > 0 ? u(rng) : 0.0;
      super[ui] = i + 1 < n ? u(rng) : 0.0;
      diag[ui] = (std::abs(sub[ui]) + std::abs(super[ui]) + 0.1 + std::abs(u(rng))) * (u(rng) < 0 ? -1.0 : 1.0);
      rhs[ui] = b(i) = 10.0 * u(rng);
      a(i, i) = diag[ui];
      if (i > 0) a(i, i - 1) = sub[ui];
      if (i + 1 < n) a(i, i + 1) = super[ui];
    }
    REQUIRE(gs::agent::walk::solve_tridiagonal(sub, diag, super, rhs, work));
    const Eigen::VectorXd x = a.partialPivLu().solve(b);
    double worst = 0.0;
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(rhs[static_cast<std::size_t>(i)] - x(i)));
    INFO("n = " << n);
    CHECK(worst < 1e-12 * (1.0 + x.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("a singular or mis-sized system is reported, not divided by zero", "[unit][solver]") {
  std::vector<double> sub{0, 1}, diag{1, 1}, super{1, 0}, rhs{1, 2}, work(2);
  CHECK_FALSE(gs::agent::walk::solve_tridiagonal(sub, diag, super, rhs, work));  // second pivot 1 - 1*1 = 0
  std::vector<double> small(1);
  CHECK_FALSE(gs::agent::walk::solve_tridiagonal(sub, diag, super, rhs, small));
  std::vector<double> zero{0.0}, one{1.0}, r1{1.0}, w1(1);
  CHECK_FALSE(gs::agent::walk::solve_tridiagonal(zero, zero, zero, r1, w1));
  CHECK(gs::agent::walk::solve_tridiagonal(zero, one, zero, r1, w1));
}
