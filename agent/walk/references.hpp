// The references a footstep plan implies: the ZMP reference (paper Eq. 2 in single support,
// a smooth transfer in double support) and the vertical CoM trajectory (paper Eq. 1), with the
// check of whether that vertical trajectory is feasible for the inverted pendulum.
//
// Frames and units: world frame of the plan (see footsteps.hpp), m, s.
#pragma once

#include <Eigen/Core>
#include <string>

#include "agent/walk/footsteps.hpp"
#include "agent/walk/gait_params.hpp"

namespace gs::agent::walk {

/// The ZMP reference at time t, on the ground, world frame, m.
///
/// Single support of a step (tau = t - lift in [0, Ts]): Eq. 2 in the support foot's frame,
/// p_x = p_xmin + (p_xmax - p_xmin) tau / Ts + Zmp_off forward of the sole centre, p_y = 0 (the
/// foot centre). Double support and the start/stop shifts: a cubic Hermite curve from where the
/// ZMP is to where it must be next, matching the ZMP velocity at both ends (so the reference is
/// continuous with a continuous rate). Standing: the middle of the feet plus Zmp_off forward.
[[nodiscard]] Eigen::Vector2d zmp_reference(const FootstepPlan& plan, const GaitParams& params, double t);

/// The vertical reference at one instant: c_z of Eq. 1 (pelvis above the ankle-pitch axes), m,
/// and its first and second time derivatives, m/s and m/s^2.
struct Height {
  double z = 0.0;
  double rate = 0.0;
  double accel = 0.0;
};

/// c_z at time t. Single support: Eq. 1 with step-local time tau = t - lift. Double support:
/// a cubic Hermite bridge from the end of Eq. 1 (c_z(Ts), c_z'(Ts)) to its start (a0, a1), so the
/// height is continuous with a continuous rate (the polynomial alone is not periodic: Table 2
/// jumps from -0.082 to +0.083 m/s). Stand: a0; start and stop shifts: Hermite bridges between
/// (a0, 0) and the walking curve.
[[nodiscard]] Height com_height(const FootstepPlan& plan, const GaitParams& params, double t);

/// Whether a gait's vertical CoM trajectory can be followed by the inverted pendulum.
struct VerticalFeasibility {
  bool feasible = true;          ///< g + cdd_z > 0 and c_z > 0 throughout the step cycle
  std::string reason;            ///< empty when feasible; otherwise says what fails, where and by how much
  double min_support_accel = 0;  ///< min over the step of g + cdd_z, m/s^2 (<= 0: the feet unload)
  double infeasible_time = 0;    ///< time per step with g + cdd_z <= 0, s
  double min_height = 0;         ///< min of c_z over the step, m
  double max_height = 0;         ///< max of c_z over the step, m
};

/// Checks one walking step cycle (single support on Eq. 1, then the double support bridge).
/// Paper Table 2 fails: cdd_z(0) = 2 a2 = -17.6 m/s^2, so g + cdd_z < 0 for tau < 0.014 s and
/// tau > 0.154 s. Never throws; the numbers are finite for any finite parameters.
[[nodiscard]] VerticalFeasibility check_vertical(const GaitParams& params);

}  // namespace gs::agent::walk
