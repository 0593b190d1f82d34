// Tridiagonal linear systems by the Thomas algorithm (Gaussian elimination without pivoting,
// O(n)). Stable for diagonally dominant matrices, which is what the Kagami ZMP solve produces
// whenever g + cdd_z > 0 (see com_solver.hpp).
#pragma once

#include <cstddef>
#include <span>

namespace gs::agent::walk {

/// Solves A x = d for a tridiagonal n x n matrix A with sub-diagonal `sub` (sub[0] unused),
/// diagonal `diag` and super-diagonal `super` (super[n-1] unused): row i reads
/// sub[i] x[i-1] + diag[i] x[i] + super[i] x[i+1] = d[i].
/// `rhs` holds d on entry and x on return; `work` is scratch of at least n doubles. All spans
/// must have the same length n >= 1 (work may be longer). Returns false, leaving `rhs`
/// unspecified, when a pivot is zero or not finite (the system is singular or the elimination
/// broke down); never divides by zero.
[[nodiscard]] bool solve_tridiagonal(std::span<const double> sub, std::span<const double> diag,
                                     std::span<const double> super, std::span<double> rhs,
                                     std::span<double> work);

}  // namespace gs::agent::walk
