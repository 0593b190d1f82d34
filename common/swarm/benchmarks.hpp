// The benchmark functions of the CLPSO paper (Liang, Qin, Suganthan, Baskar, IEEE TEC 10(3),
// 2006, Table II), minimised, with f = 0 at the global minimiser:
//   sphere       f = sum x_d^2                                 search +-100,    init [-100, 50]
//   rosenbrock   f = sum_{d<D} 100 (x_d^2 - x_{d+1})^2 + (x_d - 1)^2   +-2.048, init the same
//   ackley       f = -20 exp(-0.2 sqrt(sum x_d^2 / D)) - exp(sum cos(2 pi x_d) / D) + 20 + e
//                                                              search +-32.768, init [-32.768, 16]
//   griewank     f = sum x_d^2 / 4000 - prod cos(x_d / sqrt(d)) + 1     +-600, init [-600, 200]
//   weierstrass  f = sum_d sum_{k=0}^{20} a^k cos(2 pi b^k (x_d + 0.5))
//                    - D sum_{k=0}^{20} a^k cos(pi b^k), a = 0.5, b = 3   +-0.5, init [-0.5, 0.2]
//   rastrigin    f = sum x_d^2 - 10 cos(2 pi x_d) + 10                   +-5.12, init [-5.12, 2]
//   noncont_rastrigin  rastrigin of y_d = x_d if |x_d| < 0.5, else round(2 x_d) / 2 (same ranges)
//   schwefel     f = 418.9828872724338 D - sum x_d sin(sqrt|x_d|)   +-500, init the same;
//                minimiser x_d = 420.9687462275036
//   rot_<name>   <name>(M x) for ackley, griewank, weierstrass, rastrigin, noncont_rastrigin,
//                with M a rotation matrix (rotation_matrix) and the ranges of <name>; the
//                search range bounds x (a particle outside it is not evaluated), not M x.
// NOTE: Schwefel's constant is the exact minimum of x sin(sqrt x) (418.98288727...); the
// rounded 418.9829 would leave 1.3e-5 * D at the optimum, far above the published 1.27e-12.
#pragma once

#include "common/swarm/params.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gs::swarm {

/// Sphere, f = sum x_d^2.
[[nodiscard]] double sphere(std::span<const double> x);
/// Rosenbrock, f = sum_{d<D} 100 (x_d^2 - x_{d+1})^2 + (x_d - 1)^2; zero at x = (1, ..., 1).
[[nodiscard]] double rosenbrock(std::span<const double> x);
/// Ackley, as in the file comment.
[[nodiscard]] double ackley(std::span<const double> x);
/// Griewank, as in the file comment (d counts from 1 in sqrt(d)).
[[nodiscard]] double griewank(std::span<const double> x);
/// Weierstrass with a = 0.5, b = 3, kmax = 20.
[[nodiscard]] double weierstrass(std::span<const double> x);
/// Rastrigin, f = sum x_d^2 - 10 cos(2 pi x_d) + 10.
[[nodiscard]] double rastrigin(std::span<const double> x);
/// Noncontinuous Rastrigin: Rastrigin of x rounded to halves where |x_d| >= 0.5.
[[nodiscard]] double noncont_rastrigin(std::span<const double> x);
/// Schwefel, f = 418.9828872724338 D - sum x_d sin(sqrt|x_d|).
[[nodiscard]] double schwefel(std::span<const double> x);

/// A D x D rotation matrix M drawn from `seed`, as the CLPSO authors' released code makes it
/// (its orthm_generator, their reading of Salomon's method): R = G_1 G_2 ... G_D, D plane
/// rotations, each of a pair of distinct axes drawn at random by an angle uniform on
/// [0, pi/2), and M = R^T (the code evaluates the row vector x R). det M = +1. The same
/// (dimension, seed) gives the same matrix; dimension 1 gives [1].
/// NOTE: measured with CLPSO (code variant), 30-D, 200 000 evaluations, 5 seeds with a new
/// matrix per seed: rot_rastrigin 35.1 +- 4.5 with this generator, published 34.6 +- 4.59
/// (Table IV). A rotation in every one of the D(D-1)/2 planes by angles on [-pi, pi) (this
/// file's generator before) gave 88 +- 15, a Haar-uniform matrix 94 +- 21, and the reading of
/// Salomon (1996) in R's soobench (2D - 3 planes through the first and the last axis, angles on
/// [-pi/4, pi/4]) 70 +- 15: the published rotated results need the released code's milder
/// rotation, whose outputs mix about 2 coordinates each (Haar: about 11 of 30).
[[nodiscard]] Eigen::MatrixXd rotation_matrix(int dimension, std::uint64_t seed);

/// One benchmark problem of a given dimension, with its published ranges.
struct Benchmark {
  std::string name;
  int dimension = 0;
  double lower = 0.0;       ///< search range, every dimension
  double upper = 0.0;
  double init_lower = 0.0;  ///< initialisation range, every dimension
  double init_upper = 0.0;
  std::vector<double> optimum;  ///< a global minimiser (f = 0 there)
  std::function<double(std::span<const double>)> function;

  /// The value at `x` (x.size() == dimension).
  [[nodiscard]] double operator()(std::span<const double> x) const { return function(x); }
};

/// The names make_benchmark knows, in the CLPSO paper's order.
[[nodiscard]] std::vector<std::string> benchmark_names();

/// The benchmark `name` (see benchmark_names) in `dimension` dimensions; rotated ones use
/// rotation_matrix(dimension, rotation_seed). Throws std::invalid_argument naming an unknown
/// name or a dimension below 1 (below 2 for rosenbrock).
[[nodiscard]] Benchmark make_benchmark(std::string_view name, int dimension,
                                       std::uint64_t rotation_seed = 2006);

/// Sets the search and initialisation ranges of `params` to those of `benchmark`, and names its
/// dimensions x0, x1, ...
void apply_ranges(Params& params, const Benchmark& benchmark);

}  // namespace gs::swarm
