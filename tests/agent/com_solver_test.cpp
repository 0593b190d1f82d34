#include "agent/walk/com_solver.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using gs::agent::walk::PendulumScratch;
using gs::agent::walk::Start;

TEST_CASE("constant height: the solve agrees with the closed-form linear inverted pendulum", "[unit][solver]") {
  // c - tau^2 cdd = p with p(t) = p0 + v t, c(0) = c0, cd(T) = 0 has the closed form
  // c(t) = p0 + v t + A cosh(t/tau) + B sinh(t/tau), A = c0 - p0, B = -(v tau + A sinh(T/tau)) / cosh(T/tau)
  const double z = 0.286, tau = std::sqrt(z / gs::agent::walk::gravity);
  const double dt = 0.005, c0 = 0.05, p0 = 0.0, v = 0.3;
  const std::size_t n = 200;
  // the discrete end condition c(n) = c(n+1) is a zero velocity at t = (n + 1/2) dt
  const double T = (static_cast<double>(n) + 0.5) * dt;
  std::vector<double> h(n, z / gs::agent::walk::gravity), px(n), py(n), cx(n), cy(n);
  for (std::size_t i = 0; i < n; ++i) {
    px[i] = p0 + v * static_cast<double>(i + 1) * dt;
    py[i] = -0.02;
  }
  PendulumScratch scratch;
  REQUIRE(gs::agent::walk::solve_pendulum(h, px, py, dt, Start::pinned, c0, -0.02, cx, cy, scratch));
  const double A = c0 - p0, B = -(v * tau + A * std::sinh(T / tau)) / std::cosh(T / tau);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i + 1) * dt;
    const double exact = p0 + v * t + A * std::cosh(t / tau) + B * std::sinh(t / tau);
    worst = std::max(worst, std::abs(cx[i] - exact));
    CHECK(cy[i] == Approx(-0.02).margin(1e-12));  // ZMP held at the CoM: the CoM stays
  }
  // second-order discretisation error, (dt/tau)^2 / 12 relative: about 1e-6 m here
  CHECK(worst < 1e-5);
  // and it shrinks with dt squared (same problem on a grid of dt/2, its own T)
  const std::size_t n2 = 2 * n;
  const double dt2 = dt / 2, T2 = (static_cast<double>(n2) + 0.5) * dt2;
  std::vector<double> h2(n2, z / gs::agent::walk::gravity), px2(n2), py2(n2, 0.0), cx2(n2), cy2(n2);
  for (std::size_t i = 0; i < n2; ++i) px2[i] = p0 + v * static_cast<double>(i + 1) * dt2;
  REQUIRE(gs::agent::walk::solve_pendulum(h2, px2, py2, dt2, Start::pinned, c0, 0.0, cx2, cy2, scratch));
  const double B2 = -(v * tau + A * std::sinh(T2 / tau)) / std::cosh(T2 / tau);
  double worst2 = 0.0;
  for (std::size_t i = 0; i < n2; ++i) {
    const double t = static_cast<double>(i + 1) * dt2;
    worst2 = std::max(worst2, std::abs(cx2[i] - (p0 + v * t + A * std::cosh(t / tau) + B2 * std::sinh(t / tau))));
  }
  CHECK(worst2 < 0.3 * worst);
  CHECK(worst2 > 0.2 * worst);
}

TEST_CASE("the discrete ZMP equation holds on every row, also with a variable height", "[unit][solver]") {
  const double dt = 0.005;
  const std::size_t n = 120;
  std::vector<double> h(n), px(n), py(n), cx(n), cy(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i + 1) * dt;
    h[i] = (0.28 + 0.01 * std::sin(30 * t)) / (gs::agent::walk::gravity - 3.0 * std::cos(30 * t));
    px[i] = 0.1 * std::floor(t / 0.2);
    py[i] = (static_cast<int>(t / 0.2) % 2 ? 0.05 : -0.05);
  }
  PendulumScratch scratch;
  REQUIRE(gs::agent::walk::solve_pendulum(h, px, py, dt, Start::at_rest, 0.0, 0.0, cx, cy, scratch));
  auto c = [&](std::size_t i) { return i == 0 ? cx[0] : (i > n ? cx[n - 1] : cx[i - 1]); };  // c(0) = c(1), c(n+1) = c(n)
  for (std::size_t i = 1; i <= n; ++i) {
    const double alpha = -h[i - 1] / (dt * dt), beta = 1.0 + 2.0 * h[i - 1] / (dt * dt);
    CHECK(alpha * c(i - 1) + beta * c(i) + alpha * c(i + 1) == Approx(px[i - 1]).margin(1e-10));
  }
}

TEST_CASE("a non-positive h (g + cdd_z <= 0) is refused, not solved into NaN", "[unit][solver]") {
  std::vector<double> h{0.03, -0.01, 0.03}, p(3, 0.0), cx(3), cy(3);
  PendulumScratch scratch;
  CHECK_FALSE(gs::agent::walk::solve_pendulum(h, p, p, 0.005, Start::pinned, 0.0, 0.0, cx, cy, scratch));
  std::vector<double> one{0.03}, p1{0.0}, c1(1);
  CHECK_FALSE(gs::agent::walk::solve_pendulum(one, p1, p1, 0.005, Start::pinned, 0.0, 0.0, c1, c1, scratch));
}
