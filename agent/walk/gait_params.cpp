#include "agent/walk/gait_params.hpp"
#include "common/units.hpp"

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace gs::agent::walk {
namespace {

using units::deg;

// one row per parameter: the descriptor and where it lives in the struct
struct Entry {
  ParamInfo info;
  double GaitParams::*member;
};

const GaitParams defaults{};

// NOTE: the bounds are the optimizer's search box and also the allowed range. They contain
// Table 2 with margin; a0 stays below the straight-leg hip height of robot type 0 (0.22 m).
// The feedback gains stay below what turns the 2-cycle command latency into an oscillation.
const std::array<Entry, 34>& entries() {
  static const std::array<Entry, 34> table{{
      {{"a0", "m", "Eq. 1 constant term: pelvis height above the ankle-pitch axis at lift-off", defaults.a0, {0.12, 0.215}}, &GaitParams::a0},
      {{"a1", "m/s", "Eq. 1 linear coefficient", defaults.a1, {-1.0, 1.0}}, &GaitParams::a1},
      {{"a2", "m/s^2", "Eq. 1 quadratic coefficient", defaults.a2, {-30.0, 30.0}}, &GaitParams::a2},
      {{"a3", "m/s^3", "Eq. 1 cubic coefficient", defaults.a3, {-300.0, 300.0}}, &GaitParams::a3},
      {{"a4", "m/s^4", "Eq. 1 quartic coefficient", defaults.a4, {-1000.0, 1000.0}}, &GaitParams::a4},
      {{"Ds", "m", "step length: the largest forward step (footholds apart)", defaults.step_length, {0.0, 0.2}}, &GaitParams::step_length},
      {{"Dw", "m", "step width: lateral distance between the feet centres", defaults.step_width, {0.08, 0.2}}, &GaitParams::step_width},
      {{"Hsw", "m", "largest height of the swing foot", defaults.swing_height, {0.005, 0.1}}, &GaitParams::swing_height},
      {{"S_theta", "rad", "largest turn of the body per step", defaults.turn_angle, {0.0, 15.0 * deg}}, &GaitParams::turn_angle},
      {{"Ts", "s", "step period: single support duration", defaults.step_period, {0.08, 0.6}}, &GaitParams::step_period},
      {{"Td", "s", "double support duration (must be shorter than Ts)", defaults.double_support, {0.005, 0.3}}, &GaitParams::double_support},
      {{"Zmp_off", "m", "constant forward offset of the ZMP reference", defaults.zmp_offset, {-0.05, 0.05}}, &GaitParams::zmp_offset},
      {{"x_f", "m", "forward distance from the pelvis point to the CoM", defaults.com_offset, {-0.05, 0.05}}, &GaitParams::com_offset},
      {{"D_lat", "m", "largest sideways body motion per step (omnidirectional walk)", defaults.lateral_step, {0.0, 0.04}}, &GaitParams::lateral_step},
      {{"p_xmin", "m", "Eq. 2 ZMP at lift-off (heel end), forward of the sole centre", defaults.zmp_heel, {-0.06, 0.06}}, &GaitParams::zmp_heel},
      {{"p_xmax", "m", "Eq. 2 ZMP at landing (toe end), forward of the sole centre", defaults.zmp_toe, {-0.06, 0.06}}, &GaitParams::zmp_toe},
      {{"swing_ramp", "", "swing profile: 0 quintic, else the share of the swing spent speeding up and down", defaults.swing_ramp, {0.0, 0.5}}, &GaitParams::swing_ramp},
      {{"torso_pitch", "rad", "planned forward lean of the torso", defaults.torso_pitch, {-0.1, 0.4}}, &GaitParams::torso_pitch},
      {{"arm_pitch", "rad", "shoulder pitch of both arms (0 forward, -pi/2 down)", defaults.arm_pitch, {-1.8, 0.3}}, &GaitParams::arm_pitch},
      {{"arm_swing", "rad/m", "shoulder pitch per m the opposite foot is ahead of the feet's middle", defaults.arm_swing, {0.0, 12.0}}, &GaitParams::arm_swing},
      {{"lead", "s", "targets are taken this far ahead of the perception (command latency)", defaults.lead, {0.0, 0.08}}, &GaitParams::lead},
      {{"predict", "", "weight of the command in flight in the joint controller's prediction", defaults.predict, {0.0, 1.0}}, &GaitParams::predict},
      {{"k_ankle_pitch", "rad/rad", "stance ankle pitch per rad of torso pitch error", defaults.k_ankle_pitch, {0.0, 1.5}}, &GaitParams::k_ankle_pitch},
      {{"k_ankle_pitch_rate", "s", "stance ankle pitch per rad/s of torso pitch rate", defaults.k_ankle_pitch_rate, {0.0, 0.2}}, &GaitParams::k_ankle_pitch_rate},
      {{"k_hip_pitch", "rad/rad", "stance hip pitch per rad of torso pitch error", defaults.k_hip_pitch, {0.0, 1.5}}, &GaitParams::k_hip_pitch},
      {{"k_ankle_roll", "rad/rad", "stance ankle roll per rad of torso roll error", defaults.k_ankle_roll, {0.0, 1.5}}, &GaitParams::k_ankle_roll},
      {{"k_ankle_roll_rate", "s", "stance ankle roll per rad/s of torso roll rate", defaults.k_ankle_roll_rate, {0.0, 0.2}}, &GaitParams::k_ankle_roll_rate},
      {{"k_hip_roll", "rad/rad", "stance hip roll per rad of torso roll error", defaults.k_hip_roll, {0.0, 1.5}}, &GaitParams::k_hip_roll},
      {{"k_com", "", "share of the measured CoM error fed back into the torso target", defaults.k_com, {0.0, 1.0}}, &GaitParams::k_com},
      {{"com_tracking", "", "share of the legs' own CoM motion the pelvis makes up for", defaults.com_tracking, {0.0, 1.0}}, &GaitParams::com_tracking},
      {{"start_hold", "s", "the walk stands this long before its ZMP moves", defaults.start_hold, {0.0, 2.0}}, &GaitParams::start_hold},
      {{"start_shift", "s", "the ZMP's shift onto the first support foot", defaults.start_shift, {0.05, 1.0}}, &GaitParams::start_shift},
      {{"ramp_steps", "steps", "the first steps grow to the full one over this many steps (rounded)", defaults.ramp_steps, {0.0, 10.0}}, &GaitParams::ramp_steps},
      {{"kp", "1/s", "joint controller gain (velocity per rad of error)", defaults.kp, {5.0, 50.0}}, &GaitParams::kp},
  }};
  return table;
}

const Entry& entry(std::string_view name) {
  for (const auto& e : entries())
    if (e.info.name == name) return e;
  throw std::invalid_argument("unknown gait parameter '" + std::string(name) + "'");
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

std::span<const ParamInfo> GaitParams::info() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const auto& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

std::vector<std::string> GaitParams::names() {
  std::vector<std::string> v;
  for (const auto& e : entries()) v.emplace_back(e.info.name);
  return v;
}

const ParamInfo& GaitParams::info(std::string_view name) { return entry(name).info; }

Bounds GaitParams::bounds(std::string_view name) { return entry(name).info.bounds; }

double GaitParams::get(std::string_view name) const { return this->*(entry(name).member); }

void GaitParams::set(std::string_view name, double value) { this->*(entry(name).member) = value; }

void GaitParams::validate() const {
  // each value inside its range (NaN fails both comparisons)
  for (const auto& e : entries()) {
    const double v = this->*(e.member);
    if (!(v >= e.info.bounds.min && v <= e.info.bounds.max))
      throw std::invalid_argument("gait parameter " + std::string(e.info.name) + " = " + number_text(v) + " " +
                                  std::string(e.info.unit) + " is outside [" + number_text(e.info.bounds.min) + ", " +
                                  number_text(e.info.bounds.max) + "]");
  }
  // the double support is shorter than the single support
  if (!(double_support < step_period))
    throw std::invalid_argument("gait parameter Td = " + number_text(double_support) +
                                " s must be shorter than Ts = " + number_text(step_period) + " s (allowed: [0.005, Ts))");
}

double GaitParams::height(double t) const { return a0 + t * (a1 + t * (a2 + t * (a3 + t * a4))); }

double GaitParams::height_rate(double t) const { return a1 + t * (2.0 * a2 + t * (3.0 * a3 + t * 4.0 * a4)); }

double GaitParams::height_accel(double t) const { return 2.0 * a2 + t * (6.0 * a3 + t * 12.0 * a4); }

GaitParams gait_preset(std::string_view name) {
  GaitParams p;
  if (name == "default") return p;
  if (name == "table2" || name == "constant-height") {
    // paper Table 2
    p.a0 = 0.1954;
    p.a1 = 0.0831;
    p.a2 = -8.7899;
    p.a3 = 98.7102;
    p.a4 = -293.648;
    p.step_length = 0.141;
    p.swing_height = 0.083;
    p.step_period = 0.168;
    p.double_support = 0.016;
    if (name == "constant-height") p.a1 = p.a2 = p.a3 = p.a4 = 0.0;
    return p;
  }
  throw std::invalid_argument("unknown gait preset '" + std::string(name) + "' (known: default, table2, constant-height)");
}

std::vector<std::string> gait_preset_names() { return {"default", "table2", "constant-height"}; }

nlohmann::json to_json(const GaitParams& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries()) j[std::string(e.info.name)] = params.*(e.member);
  return j;
}

GaitParams gait_from_json(const nlohmann::json& j, const GaitParams& base) {
  if (!j.is_object()) throw std::invalid_argument("gait parameters: expected a JSON object");
  GaitParams p = base;
  for (const auto& [key, value] : j.items()) {
    const Entry* found = nullptr;
    for (const auto& e : entries())
      if (e.info.name == key) found = &e;
    if (found == nullptr) throw std::invalid_argument("unknown gait parameter '" + key + "' in JSON");
    if (!value.is_number()) throw std::invalid_argument("gait parameter " + key + " in JSON is not a number");
    p.*(found->member) = value.get<double>();
  }
  p.validate();
  return p;
}

}  // namespace gs::agent::walk
