// The gait parameters of the walk (paper Table 1, plus the omnidirectional lateral step of
// §4.3 and the heel/toe ends of the Eq. 2 ZMP ramp), their units, defaults and the bounds an
// optimizer searches in, with JSON input/output and access by name.
//
// Timing convention: one step lasts Ts + Td: a single support phase of Ts (Eq. 1 and Eq. 2 are
// written over t in [0, Ts]) followed by a double support phase of Td. So the walking speed
// is Ds / (Ts + Td) (Table 2: 0.141 / 0.184 = 0.77 m/s).
//
// Height convention: c_z(t) of Eq. 1 is the height of the pelvis point (the midpoint of the two
// hip joint centres, where the three hip axes meet) above the ankle-pitch axes of the feet on
// the ground. That is what the paper's a0 = 0.1954 m fits (straight legs give 0.22 m on robot
// type 0). The pendulum of Eqs. 3-12 uses the whole-body CoM height above the ground, which
// the walk engine derives from the model (see WalkEngine::pendulum_offset()).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gs::agent::walk {

/// Lower and upper bound of one parameter (inclusive), in the parameter's unit.
struct Bounds {
  double min = 0.0;
  double max = 0.0;
};

/// Description of one gait parameter: its name (the paper's symbol, used in JSON and by the
/// optimizer), unit, meaning, default and the range it may take.
struct ParamInfo {
  std::string_view name;
  std::string_view unit;
  std::string_view description;
  double default_value = 0.0;
  Bounds bounds;
};

/// The gait parameters, in SI units. Members are public values; `validate()` checks them.
/// Every member has a default here and a descriptor in `GaitParams::info()`.
struct GaitParams {
  double a0 = 0.195;          ///< Eq. 1 constant term: pelvis above the ankle-pitch axis, m
  double a1 = 0.0;            ///< Eq. 1 linear coefficient, m/s
  double a2 = 0.0;            ///< Eq. 1 quadratic coefficient, m/s^2
  double a3 = 0.0;            ///< Eq. 1 cubic coefficient, m/s^3
  double a4 = 0.0;            ///< Eq. 1 quartic coefficient, m/s^4
  double step_length = 0.08;  ///< Ds: the largest forward step (footholds apart), m
  double step_width = 0.11;   ///< Dw: lateral distance between the feet centres, m
  double swing_height = 0.03; ///< Hsw: the swing foot's highest lift, m
  double turn_angle = 0.2617993877991494;  ///< S_theta: the largest turn per step, rad (15 deg)
  double step_period = 0.2;   ///< Ts: single support duration, s
  double double_support = 0.04;  ///< Td: double support duration, s
  double zmp_offset = 0.0;    ///< Zmp_off: forward offset added to the ZMP reference, m
  double com_offset = 0.02;   ///< x_f: how far the CoM is ahead of the pelvis point, m
  double lateral_step = 0.04; ///< D_lat: the largest sideways body motion per step, m
  double zmp_heel = -0.01;    ///< p_xmin: Eq. 2 ZMP start, forward of the sole centre, m
  double zmp_toe = 0.02;      ///< p_xmax: Eq. 2 ZMP end, forward of the sole centre, m

  // ---- beyond the paper's Table 1: posture, latency and feedback (defaults: off) -------------
  // Each is a gait parameter so that an optimizer can reach it; the defaults reproduce the walk
  // without them. Signs: every gain is corrective when positive (see feedback.hpp).
  double swing_ramp = 0.0;    ///< swing profile: 0 quintic, else the share of the swing spent speeding up (and down)
  double torso_pitch = 0.0;   ///< planned forward lean of the torso, rad
  double arm_pitch = 0.0;     ///< shoulder pitch (laj1, raj1) of the walk, rad (0: arms forward, -pi/2: down)
  double arm_swing = 0.0;     ///< shoulder pitch per m the opposite foot is ahead of the feet's middle, rad/m
  double lead = 0.02;         ///< targets are taken this far ahead of the perception's time, s
  double predict = 0.0;       ///< weight of the command in flight in the joint controller's prediction (0-1)
  double k_ankle_pitch = 0.0; ///< stance ankle pitch per rad of torso pitch error, rad/rad
  double k_ankle_pitch_rate = 0.0;  ///< stance ankle pitch per rad/s of torso pitch rate, s
  double k_hip_pitch = 0.0;   ///< stance hip pitch per rad of torso pitch error, rad/rad
  double k_ankle_roll = 0.0;  ///< stance ankle roll per rad of torso roll error, rad/rad
  double k_ankle_roll_rate = 0.0;   ///< stance ankle roll per rad/s of torso roll rate, s
  double k_hip_roll = 0.0;    ///< stance hip roll per rad of torso roll error, rad/rad
  double k_com = 0.0;         ///< share of the measured CoM error (against the plan) fed back into the torso target
  double com_tracking = 0.0;  ///< share of the legs' own CoM motion the pelvis makes up for (0: the pendulum CoM is pelvis + x_f)
  // ---- how the walk starts and how hard the joints are driven (the trial may override them) ----
  double start_hold = 0.5;    ///< the walk stands this long before its ZMP moves, s
  double start_shift = 0.3;   ///< the ZMP's shift onto the first support foot, s
  double ramp_steps = 0.0;    ///< the first steps grow to the full one over this many steps (rounded)
  double kp = 20.0;           ///< joint controller gain, 1/s (see joint_control.hpp)

  /// The descriptors of every parameter, in a fixed order (the order of `names()`).
  [[nodiscard]] static std::span<const ParamInfo> info();

  /// The parameter names in the order of `info()`: a0 a1 a2 a3 a4 Ds Dw Hsw S_theta Ts Td
  /// Zmp_off x_f D_lat p_xmin p_xmax, then swing_ramp torso_pitch arm_pitch arm_swing lead predict
  /// k_ankle_pitch k_ankle_pitch_rate k_hip_pitch k_ankle_roll k_ankle_roll_rate k_hip_roll k_com
  /// com_tracking start_hold start_shift ramp_steps kp.
  [[nodiscard]] static std::vector<std::string> names();

  /// The descriptor of parameter `name`; throws std::invalid_argument for an unknown name.
  [[nodiscard]] static const ParamInfo& info(std::string_view name);

  /// The search bounds of parameter `name`; throws std::invalid_argument for an unknown name.
  [[nodiscard]] static Bounds bounds(std::string_view name);

  /// The value of parameter `name`; throws std::invalid_argument for an unknown name.
  [[nodiscard]] double get(std::string_view name) const;

  /// Sets parameter `name` to `value` without checking it (call `validate()` when done, so
  /// that several values can change together). Throws std::invalid_argument for an unknown name.
  void set(std::string_view name, double value);

  /// Checks every value against its bounds and the cross-checks (Td < Ts, p_xmin and p_xmax
  /// within the bounds). Throws std::invalid_argument with a message naming the parameter, the
  /// value received and the allowed range, e.g. "gait parameter Ts = -0.1 s is outside
  /// [0.08, 0.6]". NaN and infinite values are rejected the same way.
  void validate() const;

  /// Polynomial c_z(t) of Eq. 1 at t in s (step-local time, 0 at lift-off), m.
  [[nodiscard]] double height(double t) const;
  /// First derivative of Eq. 1, m/s.
  [[nodiscard]] double height_rate(double t) const;
  /// Second derivative of Eq. 1, m/s^2.
  [[nodiscard]] double height_accel(double t) const;
};

/// The named presets: "default" (the member defaults), "table2" (paper Table 2's a0-a4, Ds,
/// Hsw, Ts, Td; the rest default) and "constant-height" (Table 2 with a1-a4 = 0, for experiment
/// 1). Throws std::invalid_argument naming the preset when there is none of that name.
[[nodiscard]] GaitParams gait_preset(std::string_view name);

/// The names accepted by `gait_preset`.
[[nodiscard]] std::vector<std::string> gait_preset_names();

/// The parameters as a JSON object {"a0": 0.1954, ...} with every parameter, SI units.
[[nodiscard]] nlohmann::json to_json(const GaitParams& params);

/// Parameters from a JSON object. Keys that are present override `base` (so a file may list
/// only what differs); the result is validated. Throws std::invalid_argument naming the key
/// for an unknown key, a value that is not a number or a value out of range.
[[nodiscard]] GaitParams gait_from_json(const nlohmann::json& j, const GaitParams& base = GaitParams{});

}  // namespace gs::agent::walk
