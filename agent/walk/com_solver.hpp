// Horizontal CoM from a ZMP reference by Kagami's method: S. Kagami, T. Kitagawa, K. Nishiwaki,
// T. Sugihara, M. Inaba, H. Inoue, "A fast dynamically equilibrated walking trajectory
// generation method of humanoid robot", Autonomous Robots 12 (2002) 71-82; paper Eqs. 5-12.
//
// The inverted pendulum with variable height (Eqs. 3/4), p = c - c_z cdd_x / (g + cdd_z), is
// discretised on a grid of step dt (Eqs. 5-6): with h_i = c_z(i) / (g + cdd_z(i)),
//   alpha_i = -h_i / dt^2,  beta_i = 1 + 2 h_i / dt^2                        (Eqs. 8-9)
//   p(i) = alpha_i c(i-1) + beta_i c(i) + alpha_i c(i+1),   i = 1..n          (Eq. 7)
// a tridiagonal system P = K C (Eq. 12) solved in O(n) by the Thomas algorithm, once per axis
// (x and y share K). The matrix is diagonally dominant with margin 1 when every h_i > 0.
//
// Boundary conditions. The paper's c(0) = c(1) and c(n) = c(n+1) (Eqs. 10-11) mean zero CoM
// velocity at both ends, which is right only when starting or stopping at rest. For a window
// that starts mid-walk, `Start::pinned` fixes c(0) to the CoM already planned there (the
// receding-window scheme of the walk engine); the far end keeps the zero-velocity condition.
#pragma once

#include <span>
#include <vector>

namespace gs::agent::walk {

/// Standard gravity used by the pendulum, m/s^2 (rcssserver3d uses 9.81).
inline constexpr double gravity = 9.81;

/// How the first sample of a window is constrained.
enum class Start {
  pinned,   ///< c(0) is given (the value planned before); the unknowns are c(1)..c(n)
  at_rest,  ///< paper Eq. 10: c(0) = c(1); the unknowns are c(1)..c(n) and c(0) = c(1)
};

/// Scratch memory for `solve_pendulum`, reused between calls so that solving does not allocate
/// once the vectors have grown to the window length.
struct PendulumScratch {
  std::vector<double> sub, diag, super, work;
};

/// Solves Eq. 7 for both horizontal axes on one window.
///
/// @param h   h_i = c_z / (g + cdd_z) in s^2 for i = 1..n (h[0] is sample 1); every value must
///            be positive (the caller clamps; see WalkEngine) or the solve reports failure.
/// @param px  ZMP reference x at samples 1..n, m (world frame).
/// @param py  ZMP reference y at samples 1..n, m.
/// @param dt  grid step, s (> 0).
/// @param start   the start condition; with Start::pinned, (c0x, c0y) is the CoM at sample 0.
/// @param cx,cy   outputs: CoM at samples 1..n, m. All spans have length n >= 2.
/// @return false (outputs unspecified) when the sizes differ, n < 2, dt <= 0, some h_i <= 0
///         or the elimination breaks down; true otherwise.
[[nodiscard]] bool solve_pendulum(std::span<const double> h, std::span<const double> px, std::span<const double> py,
                                  double dt, Start start, double c0x, double c0y, std::span<double> cx,
                                  std::span<double> cy, PendulumScratch& scratch);

}  // namespace gs::agent::walk
