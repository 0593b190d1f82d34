#include "common/swarm/benchmarks.hpp"

#include "common/swarm/rng.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gs::swarm {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double schwefel_min = 418.9828872724338;  // max of x sin(sqrt x) on [0, 500]
constexpr double schwefel_argmin = 420.9687462275036;

// rastrigin's rounding to halves outside |x| < 0.5
double round_half(double x) { return std::abs(x) < 0.5 ? x : std::round(2.0 * x) / 2.0; }

// the function of y = M x
std::function<double(std::span<const double>)> rotated(
    double (*base)(std::span<const double>), Eigen::MatrixXd m) {
  return [base, m = std::move(m)](std::span<const double> x) {
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
    const Eigen::VectorXd y = m * xv;
    return base(std::span<const double>(y.data(), static_cast<std::size_t>(y.size())));
  };
}

}  // namespace

double sphere(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return sum;
}

double rosenbrock(std::span<const double> x) {
  double sum = 0.0;
  for (std::size_t d = 0; d + 1 < x.size(); ++d) {
    const double a = x[d] * x[d] - x[d + 1];
    const double b = x[d] - 1.0;
    sum += 100.0 * a * a + b * b;
  }
  return sum;
}

double ackley(std::span<const double> x) {
  double squares = 0.0;
  double cosines = 0.0;
  for (double v : x) {
    squares += v * v;
    cosines += std::cos(two_pi * v);
  }
  const double n = static_cast<double>(x.size());
  return -20.0 * std::exp(-0.2 * std::sqrt(squares / n)) - std::exp(cosines / n) + 20.0 +
         std::numbers::e;
}

double griewank(std::span<const double> x) {
  double sum = 0.0;
  double product = 1.0;
  for (std::size_t d = 0; d < x.size(); ++d) {
    sum += x[d] * x[d];
    product *= std::cos(x[d] / std::sqrt(static_cast<double>(d + 1)));
  }
  return sum / 4000.0 - product + 1.0;
}

double weierstrass(std::span<const double> x) {
  constexpr int kmax = 20;
  constexpr double a = 0.5;
  constexpr double b = 3.0;
  // the constant term: sum_k a^k cos(2 pi b^k 0.5)
  double offset = 0.0;
  double ak = 1.0;
  double bk = 1.0;
  for (int k = 0; k <= kmax; ++k, ak *= a, bk *= b) offset += ak * std::cos(std::numbers::pi * bk);
  // the sum over dimensions
  double sum = 0.0;
  for (double v : x) {
    ak = 1.0;
    bk = 1.0;
    for (int k = 0; k <= kmax; ++k, ak *= a, bk *= b) sum += ak * std::cos(two_pi * bk * (v + 0.5));
  }
  return sum - static_cast<double>(x.size()) * offset;
}

double rastrigin(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) sum += v * v - 10.0 * std::cos(two_pi * v) + 10.0;
  return sum;
}

double noncont_rastrigin(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) {
    const double y = round_half(v);
    sum += y * y - 10.0 * std::cos(two_pi * y) + 10.0;
  }
  return sum;
}

double schwefel(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) sum += v * std::sin(std::sqrt(std::abs(v)));
  return schwefel_min * static_cast<double>(x.size()) - sum;
}

Eigen::MatrixXd rotation_matrix(int dimension, std::uint64_t seed) {
  if (dimension < 1)
    throw std::invalid_argument("rotation_matrix: dimension " + std::to_string(dimension));
  Rng rng(seed);
  Eigen::MatrixXd r = Eigen::MatrixXd::Identity(dimension, dimension);
  if (dimension == 1) return r;
  // D plane rotations, each of two distinct random axes by an angle on [0, pi/2), multiplied
  // from the right: R = G_1 G_2 ... G_D
  for (int k = 0; k < dimension; ++k) {
    const auto a = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(dimension)));
    auto b = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(dimension - 1)));
    if (b >= a) ++b;
    const double angle = rng.uniform(0.0, std::numbers::pi / 2.0);
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    // columns a and b of R G, G = I except G_aa = G_bb = c, G_ab = -s, G_ba = s
    const Eigen::VectorXd ca = r.col(a);
    const Eigen::VectorXd cb = r.col(b);
    r.col(a) = c * ca + s * cb;
    r.col(b) = c * cb - s * ca;
  }
  // y = R^T x: the released code multiplies the row vector x by R
  return r.transpose();
}

std::vector<std::string> benchmark_names() {
  return {"sphere",      "rosenbrock",      "ackley",           "griewank",
          "weierstrass", "rastrigin",       "noncont_rastrigin", "schwefel",
          "rot_ackley",  "rot_griewank",    "rot_weierstrass",  "rot_rastrigin",
          "rot_noncont_rastrigin"};
}

Benchmark make_benchmark(std::string_view name, int dimension, std::uint64_t rotation_seed) {
  // the base functions with their Table II ranges and minimiser coordinate
  struct Entry {
    std::string_view name;
    double (*function)(std::span<const double>);
    double range, init_upper, argmin;
    bool rotatable;
  };
  static constexpr Entry entries[] = {
      {"sphere", sphere, 100.0, 50.0, 0.0, false},
      {"rosenbrock", rosenbrock, 2.048, 2.048, 1.0, false},
      {"ackley", ackley, 32.768, 16.0, 0.0, true},
      {"griewank", griewank, 600.0, 200.0, 0.0, true},
      {"weierstrass", weierstrass, 0.5, 0.2, 0.0, true},
      {"rastrigin", rastrigin, 5.12, 2.0, 0.0, true},
      {"noncont_rastrigin", noncont_rastrigin, 5.12, 2.0, 0.0, true},
      {"schwefel", schwefel, 500.0, 500.0, schwefel_argmin, false},
  };
  const std::string full(name);
  const bool rot = name.starts_with("rot_");
  const std::string_view base = rot ? name.substr(4) : name;
  const Entry* entry = nullptr;
  for (const auto& e : entries)
    if (e.name == base && (e.rotatable || !rot)) entry = &e;
  if (entry == nullptr) {
    std::string known;
    for (const auto& n : benchmark_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("benchmark '" + full + "' is not one of " + known);
  }
  if (dimension < (base == "rosenbrock" ? 2 : 1))
    throw std::invalid_argument("benchmark '" + full + "': dimension " + std::to_string(dimension) +
                                " is too small");

  // ranges and minimiser; the rotated ones evaluate f(M x) and keep their minimiser at 0
  Benchmark b;
  b.name = full;
  b.dimension = dimension;
  b.lower = -entry->range;
  b.upper = entry->range;
  b.init_lower = -entry->range;
  b.init_upper = entry->init_upper;
  b.optimum.assign(static_cast<std::size_t>(dimension), entry->argmin);
  if (rot)
    b.function = rotated(entry->function, rotation_matrix(dimension, rotation_seed));
  else
    b.function = entry->function;
  return b;
}

void apply_ranges(Params& params, const Benchmark& benchmark) {
  const auto n = static_cast<std::size_t>(benchmark.dimension);
  params.lower.assign(n, benchmark.lower);
  params.upper.assign(n, benchmark.upper);
  params.init_lower.assign(n, benchmark.init_lower);
  params.init_upper.assign(n, benchmark.init_upper);
  params.names.clear();
  for (std::size_t d = 0; d < n; ++d) {
    // NOTE: not "x" + to_string(d), which GCC 12 flags with a false -Wrestrict (bug 105329)
    std::string name = std::to_string(d);
    name.insert(name.begin(), 'x');
    params.names.push_back(std::move(name));
  }
}

}  // namespace gs::swarm
