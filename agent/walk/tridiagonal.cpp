#include "agent/walk/tridiagonal.hpp"

#include <cmath>

namespace gs::agent::walk {

bool solve_tridiagonal(std::span<const double> sub, std::span<const double> diag, std::span<const double> super,
                       std::span<double> rhs, std::span<double> work) {
  const std::size_t n = diag.size();
  if (n == 0 || sub.size() != n || super.size() != n || rhs.size() != n || work.size() < n) return false;

  // forward sweep: work[i] is the modified super-diagonal, rhs[i] the modified right side
  double pivot = diag[0];
  if (!(std::isfinite(pivot) && pivot != 0.0)) return false;
  work[0] = super[0] / pivot;
  rhs[0] /= pivot;
  for (std::size_t i = 1; i < n; ++i) {
    pivot = diag[i] - sub[i] * work[i - 1];
    if (!(std::isfinite(pivot) && pivot != 0.0)) return false;
    work[i] = (i + 1 < n) ? super[i] / pivot : 0.0;
    rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / pivot;
  }

  // back substitution
  for (std::size_t i = n - 1; i-- > 0;) rhs[i] -= work[i] * rhs[i + 1];
  return true;
}

}  // namespace gs::agent::walk
