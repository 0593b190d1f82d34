#include "agent/walk/com_solver.hpp"

#include <algorithm>

#include "agent/walk/tridiagonal.hpp"

namespace gs::agent::walk {

bool solve_pendulum(std::span<const double> h, std::span<const double> px, std::span<const double> py, double dt,
                    Start start, double c0x, double c0y, std::span<double> cx, std::span<double> cy,
                    PendulumScratch& scratch) {
  const std::size_t n = h.size();
  if (n < 2 || px.size() != n || py.size() != n || cx.size() != n || cy.size() != n || !(dt > 0.0)) return false;
  scratch.sub.resize(n);
  scratch.diag.resize(n);
  scratch.super.resize(n);
  scratch.work.resize(n);

  // rows of Eq. 7 with alpha_i, beta_i of Eqs. 8-9
  const double inv_dt2 = 1.0 / (dt * dt);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(h[i] > 0.0)) return false;
    const double alpha = -h[i] * inv_dt2;
    scratch.sub[i] = alpha;
    scratch.diag[i] = 1.0 - 2.0 * alpha;
    scratch.super[i] = alpha;
    cx[i] = px[i];
    cy[i] = py[i];
  }

  // first row: a pinned c(0) moves to the right side; at rest folds c(0) = c(1) in (Eq. 10)
  const double alpha1 = scratch.sub[0];
  if (start == Start::pinned) {
    cx[0] -= alpha1 * c0x;
    cy[0] -= alpha1 * c0y;
  } else {
    scratch.diag[0] += alpha1;
  }
  // last row: c(n+1) = c(n) (Eq. 11)
  scratch.diag[n - 1] += scratch.super[n - 1];

  // one Thomas sweep per axis
  return solve_tridiagonal(scratch.sub, scratch.diag, scratch.super, cx, scratch.work) &&
         solve_tridiagonal(scratch.sub, scratch.diag, scratch.super, cy, scratch.work);
}

}  // namespace gs::agent::walk
