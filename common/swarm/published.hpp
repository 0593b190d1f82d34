// The published results of CLPSO and of PSO with inertia weight (PSO-w), Liang, Qin,
// Suganthan, Baskar, IEEE TEC 10(3):281-295, 2006: Table IV (30-D: ps = 40, 200 000
// evaluations) with both rows, Table III (10-D: ps = 10, 30 000 evaluations) with CLPSO's;
// 30 runs, mean and standard deviation of f(x_best) - f(x*), as printed. Used by the tests and
// the table program to compare our runs with the paper's.
#pragma once

#include <array>
#include <string_view>

namespace gs::swarm {

/// One row of Table IV for one function.
struct PublishedResult {
  int number;                 ///< the function's number in the paper (1 to 13)
  std::string_view function;  ///< its name in make_benchmark
  double clpso_mean;
  double clpso_std;
  double psow_mean;
  double psow_std;
};

/// Table IV's CLPSO and PSO-w rows for the 13 functions make_benchmark knows.
inline constexpr std::array<PublishedResult, 13> published_table_iv{{
    {1, "sphere", 4.46e-14, 1.73e-14, 9.78e-30, 2.50e-29},
    {2, "rosenbrock", 2.10e+01, 2.98e+00, 2.93e+01, 2.51e+01},
    {3, "ackley", 0.0, 0.0, 3.94e-14, 1.12e+00},
    {4, "griewank", 3.14e-10, 4.64e-10, 8.13e-03, 7.16e-03},
    {5, "weierstrass", 3.45e-07, 1.94e-07, 1.30e-04, 3.30e-04},
    {6, "rastrigin", 4.85e-10, 3.63e-10, 2.90e+01, 7.70e+00},
    {7, "noncont_rastrigin", 4.36e-10, 2.44e-10, 2.97e+01, 1.39e+01},
    {8, "schwefel", 1.27e-12, 8.79e-13, 1.10e+03, 2.56e+02},
    {9, "rot_ackley", 3.43e-04, 1.91e-04, 1.71e+00, 4.38e-01},
    {10, "rot_griewank", 7.04e-10, 1.25e-11, 1.77e-02, 1.53e-02},
    {11, "rot_weierstrass", 3.07e+00, 1.61e+00, 7.00e+00, 1.98e+00},
    {12, "rot_rastrigin", 3.46e+01, 4.59e+00, 6.87e+01, 2.05e+01},
    {13, "rot_noncont_rastrigin", 3.77e+01, 5.56e+00, 6.32e+01, 1.79e+01},
}};

/// One CLPSO row of Table III (D = 10, ps = 10, 30 000 evaluations, 30 runs) for one function.
struct PublishedClpso {
  int number;                 ///< the function's number in the paper (1 to 13)
  std::string_view function;  ///< its name in make_benchmark
  double mean;
  double std;
};

/// Table III's CLPSO row (10-D) for the 13 functions make_benchmark knows, as printed.
inline constexpr std::array<PublishedClpso, 13> published_table_iii{{
    {1, "sphere", 5.15e-29, 2.16e-28},
    {2, "rosenbrock", 2.46e+00, 1.70e+00},
    {3, "ackley", 4.32e-14, 2.55e-14},
    {4, "griewank", 4.56e-03, 4.81e-03},
    {5, "weierstrass", 0.0, 0.0},
    {6, "rastrigin", 0.0, 0.0},
    {7, "noncont_rastrigin", 0.0, 0.0},
    {8, "schwefel", 0.0, 0.0},
    {9, "rot_ackley", 3.56e-05, 1.57e-04},
    {10, "rot_griewank", 4.50e-02, 3.08e-02},
    {11, "rot_weierstrass", 3.72e-10, 4.40e-10},
    {12, "rot_rastrigin", 5.97e+00, 2.88e+00},
    {13, "rot_noncont_rastrigin", 5.44e+00, 1.39e+00},
}};

}  // namespace gs::swarm
