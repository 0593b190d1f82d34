#include "agent/runtime/trial.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <deque>
#include <numbers>
#include <random>
#include <stdexcept>

#include "agent/walk/feedback.hpp"

namespace gs::agent {
namespace {

constexpr double kCycle = 0.02;  // s, the server's cycle


// The seeded draws of one trial's perturbation.
struct Draws {
  double heading = 0.0;       // rad
  double delay = 0.0;         // s
  double jolt_start = -1.0;   // walk time, s (-1: none)
  double jolt_pitch = 0.0;    // rad
  double jolt_roll = 0.0;     // rad
  double clock_at = -1.0;     // walk time of the clock step, s (-1: none)
  double clock_step = 0.0;    // s
  std::uint64_t jitter_seed = 0;  // the GYR noise's own stream
};

Draws draw(const Perturbation& p, double duration) {
  Draws d;
  if (p.seed == 0) return d;
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  d.heading = p.heading * u(rng);
  d.delay = p.delay * 0.5 * (1.0 + u(rng));
  const double when = 0.5 * (1.0 + u(rng));
  const double sign_pitch = u(rng) < 0.0 ? -1.0 : 1.0, sign_roll = u(rng) < 0.0 ? -1.0 : 1.0;
  if (p.jolt > 0.0 && duration > 2.0) {
    d.jolt_start = 1.0 + when * (duration - 2.0);
    d.jolt_pitch = sign_pitch * p.jolt;
    d.jolt_roll = sign_roll * 0.5 * p.jolt;
  }
  // drawn after the draws above, so that a configuration without them draws as before
  if (p.clock_step > 0.0 && duration > 2.0) {
    d.clock_at = 1.0 + 0.5 * (1.0 + u(rng)) * (duration - 2.0);
    d.clock_step = (u(rng) < 0.0 ? -1.0 : 1.0) * p.clock_step;
  }
  if (p.gyro_jitter > 0.0) d.jitter_seed = rng();
  return d;
}

// The sole frame of each foot in the torso frame, from the measured leg angles.
struct MeasuredLegs {
  walk::LegAngles left{}, right{};
  Eigen::Isometry3d left_sole, right_sole;
};

MeasuredLegs measure_legs(const walk::LegGeometry& geometry, const std::array<std::size_t, 12>& idx,
                          const RobotState& s) {
  MeasuredLegs m;
  for (std::size_t k = 0; k < 6; ++k) {
    m.left[k] = s.joint_angle[idx[k]];
    m.right[k] = s.joint_angle[idx[k + 6]];
  }
  m.left_sole = walk::leg_fk(geometry, walk::Side::left, m.left);
  m.right_sole = walk::leg_fk(geometry, walk::Side::right, m.right);
  return m;
}

// Foot-body centre relative to the sole centre, foot frame (torso axes), and the model-to-torso
// axis change (model: x right, y forward, z up; torso: x forward, y left, z up).
struct FootFrames {
  Eigen::Vector3d left_offset, right_offset;
  Eigen::Matrix3d model_to_torso;
};

FootFrames foot_frames(const model::RobotType& type, const walk::LegGeometry& geometry) {
  FootFrames f;
  f.model_to_torso << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  auto offset = [&](const char* body, walk::Side side) {
    const int b = type.body_index(body);
    if (b < 0) throw std::runtime_error(std::string("robot type has no body ") + body);
    return Eigen::Vector3d(f.model_to_torso * type.bodies[static_cast<std::size_t>(b)].pos - geometry.leg(side).sole);
  };
  f.left_offset = offset("lfoot", walk::Side::left);
  f.right_offset = offset("rfoot", walk::Side::right);
  return f;
}

// The measured ZMP in the levelled torso frame, or nothing when no foot carries weight.
std::optional<Eigen::Vector2d> zmp_measured(const RobotState& s, const MeasuredLegs& legs, const FootFrames& ff,
                                            const Eigen::Matrix3d& level) {
  auto in_torso = [&](const std::optional<FootForce>& f) -> std::optional<FootForce> {
    if (!f) return std::nullopt;
    return FootForce{ff.model_to_torso * f->centre, ff.model_to_torso * f->force};
  };
  const Eigen::Matrix3d lr = level * legs.left_sole.linear(), rr = level * legs.right_sole.linear();
  const Eigen::Vector3d lp = level * (legs.left_sole * ff.left_offset);
  const Eigen::Vector3d rp = level * (legs.right_sole * ff.right_offset);
  const auto z = measured_zmp(in_torso(s.left_foot), lr, lp, in_torso(s.right_foot), rr, rp);
  if (!z) return std::nullopt;
  return z->head<2>();
}

// A world-frame point of the plan seen from the planned torso (its heading along x).
Eigen::Vector2d plan_to_torso(const walk::WalkTargets& tg, const Eigen::Vector2d& p) {
  return Eigen::Rotation2Dd(-tg.torso_yaw) * (p - tg.torso.head<2>());
}

}  // namespace

std::array<std::size_t, 12> leg_indices(const model::RobotType& type) {
  std::array<std::size_t, 12> idx{};
  for (std::size_t k = 0; k < 12; ++k) {
    const int i = type.joint_index(walk::leg_joint_names[k]);
    if (i < 0) throw std::runtime_error("robot type has no joint " + std::string(walk::leg_joint_names[k]));
    idx[k] = static_cast<std::size_t>(i);
  }
  return idx;
}

void TrialOptions::validate() const {
  auto bad = [](const char* name, double v, const char* range) {
    throw std::invalid_argument(std::string("trial option ") + name + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(duration > 0.0 && duration <= 600.0)) bad("duration", duration, "in (0, 600] s");
  if (!(settle >= 0.0 && settle <= 60.0)) bad("settle", settle, "in [0, 60] s");
  if (!(prepare >= 0.0 && prepare <= 10.0)) bad("prepare", prepare, "in [0, 10] s");
  if (!(std::abs(start_x) <= 15.0 && std::abs(start_y) <= 10.0))
    throw std::invalid_argument("trial start (" + std::to_string(start_x) + ", " + std::to_string(start_y) +
                                ") is off the 30 m x 20 m field");
  if (!std::isfinite(start_heading)) bad("start_heading", start_heading, "finite");
  control.validate();
  fitness.validate();
  perturb.validate();
  if (start_hold && !(*start_hold >= 0.0 && *start_hold <= 5.0)) bad("start_hold", *start_hold, "in [0, 5] s");
  if (start_shift && !(*start_shift >= 0.05 && *start_shift <= 5.0)) bad("start_shift", *start_shift, "in [0.05, 5] s");
  if (ramp_steps && !(*ramp_steps >= 0.0 && *ramp_steps <= 50.0)) bad("ramp_steps", *ramp_steps, "in [0, 50]");
  if (kp && !(*kp > 0.0 && *kp <= 50.0)) bad("kp", *kp, "in (0, 50] 1/s");
}

Nudge Nudge::parse(const std::string& text) {
  const auto colon = text.find(':'), at = text.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon)
    throw std::invalid_argument("nudge '" + text + "' is not KIND:SIZE@TIME (e.g. command:1e-12@1.5, gyro:0.01deg@2)");
  Nudge n;
  const std::string kind = text.substr(0, colon);
  if (kind == "command") n.kind = Kind::command;
  else if (kind == "gyro") n.kind = Kind::gyro;
  else if (kind == "clock") n.kind = Kind::clock;
  else throw std::invalid_argument("nudge kind '" + kind + "' is not one of command, gyro, clock");
  std::string size = text.substr(colon + 1, at - colon - 1);
  double scale = 1.0;
  if (size.size() > 3 && size.ends_with("deg")) {
    size.resize(size.size() - 3);
    scale = std::numbers::pi / 180.0;
  }
  auto number = [&](const std::string& s, const char* what) {
    std::size_t used = 0;
    double v = std::numeric_limits<double>::quiet_NaN();
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || !std::isfinite(v))
      throw std::invalid_argument("nudge '" + text + "': " + what + " '" + s + "' is not a number");
    return v;
  };
  n.size = number(size, "size") * scale;
  n.at = number(text.substr(at + 1), "time");
  if (!(n.at >= 0.0)) throw std::invalid_argument("nudge '" + text + "': the time must be >= 0 s");
  return n;
}

void Perturbation::validate() const {
  auto bad = [](const char* name, double v, const char* range) {
    throw std::invalid_argument(std::string("trial perturbation ") + name + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(heading >= 0.0 && heading <= 0.5)) bad("heading", heading, "in [0, 0.5] rad");
  if (!(delay >= 0.0 && delay <= 5.0)) bad("delay", delay, "in [0, 5] s");
  if (!(jolt >= 0.0 && jolt <= 0.5)) bad("jolt", jolt, "in [0, 0.5] rad");
  if (!(jolt_length > 0.0 && jolt_length <= 1.0)) bad("jolt_length", jolt_length, "in (0, 1] s");
  if (!(gyro_jitter >= 0.0 && gyro_jitter <= 0.2)) bad("gyro_jitter", gyro_jitter, "in [0, 0.2] rad/s");
  if (!(clock_step >= 0.0 && clock_step <= 0.1)) bad("clock_step", clock_step, "in [0, 0.1] s");
}

std::array<int, 2> arm_indices(const model::RobotType& type) {
  return {type.joint_index("laj1"), type.joint_index("raj1")};
}

JointControlOptions walk_control(const JointControlOptions& base, const walk::GaitParams& gait,
                                 std::optional<double> kp) {
  JointControlOptions o = base;
  o.kp = kp.value_or(gait.kp);
  o.predict = gait.predict;
  return o;
}

walk::WalkOptions walk_timing(const walk::WalkOptions& base, const walk::GaitParams& gait,
                              std::optional<double> start_hold, std::optional<double> start_shift,
                              std::optional<double> ramp_steps) {
  walk::WalkOptions o = base;
  o.timing.start_hold = start_hold.value_or(gait.start_hold);
  o.timing.start_shift = start_shift.value_or(gait.start_shift);
  o.timing.ramp_steps = static_cast<int>(std::lround(ramp_steps.value_or(gait.ramp_steps)));
  return o;
}

walk::WalkTargets walk_command(walk::WalkEngine& engine, const walk::WalkTargets& now, double t,
                               const walk::GaitParams& gait,
                               const walk::LegGeometry& geometry, const std::array<std::size_t, 12>& legs,
                               const std::array<int, 2>& arms, const AgentSession& session,
                               Eigen::Vector2d* com_error) {
  const RobotState& s = session.state();
  walk::WalkTargets cmd = engine.targets_at(t + gait.lead);
  if (gait.k_com != 0.0 || com_error) {
    std::array<double, 12> measured{};
    for (std::size_t k = 0; k < 12; ++k) measured[k] = s.joint_angle[legs[k]];
    std::array<double, 2> arm_now{0.0, 0.0};
    for (std::size_t a = 0; a < 2; ++a)
      if (arms[a] >= 0) arm_now[a] = s.joint_angle[static_cast<std::size_t>(arms[a])];
    const Eigen::Matrix3d lean = Eigen::AngleAxisd(now.torso_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector2d error =
        walk::com_over_stance(geometry, measured, arm_now, session.estimator().levelling(), now) -
        walk::com_over_stance(geometry, now.joints, now.arms, lean, now);
    walk::apply_com_feedback(geometry, gait, error, cmd);
    if (com_error) *com_error = error;
  }
  walk::apply_attitude_feedback(gait, walk::Attitude{s.pitch, s.roll, s.gyro.y(), s.gyro.x()}, cmd);
  return cmd;
}

TrialResult run_trial(AgentSession& session, Trainer* trainer, const walk::GaitParams& gait,
                      const TrialOptions& options) {
  options.validate();
  TrialResult result;
  const long first_cycle = session.cycles();
  const long irregular0 = session.state().clock_irregular;
  const model::RobotType& type = session.robot_type();
  const auto geometry = walk::LegGeometry::from_model(type);
  const auto idx = leg_indices(type);
  const auto arms = arm_indices(type);
  const auto feet = foot_frames(type, geometry);
  const Draws draws = draw(options.perturb, options.duration);

  // the walk: enough steps to fill the trial, then the closing step
  walk::StepRequest request = options.request;
  if (std::isnan(request.forward)) request.forward = gait.step_length;
  const walk::WalkOptions walk_options =
      walk_timing(options.walk, gait, options.start_hold, options.start_shift, options.ramp_steps);
  const JointControlOptions control_options = walk_control(options.control, gait, options.kp);
  const double step_time = gait.step_period + gait.double_support;
  const int steps = static_cast<int>(std::ceil((options.duration + gait.lead) / step_time)) + 2;
  std::optional<walk::WalkEngine> engine;
  walk::WalkTargets stand;
  try {
    control_options.validate();
    engine.emplace(gait, geometry, request, steps, walk_options);
    stand = walk::standing_pose(gait, geometry, walk_options);
  } catch (const std::invalid_argument& e) {
    result.error = std::string("gait rejected: ") + e.what();
    result.fell = true;
    result.terms.f_falling = options.fitness.fall_penalty;
    result.terms.F = -options.fitness.fall_penalty;
    return result;
  }
  result.feasible = engine->feasibility().feasible;
  result.infeasible_reason = engine->feasibility().reason;
  // the plan against its own model, over the walk (no feedback): targets the legs can take, and
  // a CoM whose ZMP is the reference. NOTE: from the first cycle after 0: the ZMP of the plan's
  // first grid sample takes the start's velocity for an acceleration (Eq. 6 at the boundary)
  {
    int cycles = 0, outside = 0;
    for (double tp = kCycle; tp < options.duration - 1e-9; tp += kCycle, ++cycles) {
      const walk::WalkTargets tg = engine->targets_at(tp);
      if (!tg.reachable || !tg.within_limits) ++outside;
      result.plan_zmp_miss = std::max(result.plan_zmp_miss, (tg.zmp - tg.zmp_ref).norm());
    }
    result.plan_outside = cycles > 0 ? static_cast<double>(outside) / cycles : 0.0;
  }

  JointController control(type, control_options);
  std::vector<double> targets(type.joints.size(), 0.0);
  auto set_targets = [&](const walk::WalkTargets& tg) {
    for (std::size_t k = 0; k < 12; ++k) targets[idx[k]] = tg.joints[k];
    for (std::size_t a = 0; a < 2; ++a)
      if (arms[a] >= 0) targets[static_cast<std::size_t>(arms[a])] = tg.arms[a];
  };
  auto hold_stand = [&](double seconds) {
    set_targets(stand);
    const int cycles = static_cast<int>(std::lround(seconds / kCycle));
    for (int c = 0; c < cycles; ++c) {
      session.step(control.commands(targets, session.state().joint_angle));
      if (trainer) trainer->drain();
    }
  };
  // from wherever the joints are to the standing pose, every joint arriving at the same time
  // (a smoothstep over `seconds`), so that the body stays balanced on the way
  auto go_to_stand = [&](double seconds) {
    set_targets(stand);
    const std::vector<double> from = session.state().joint_angle, to = targets;
    const int cycles = std::max(1, static_cast<int>(std::lround(seconds / kCycle)));
    for (int c = 1; c <= cycles; ++c) {
      const double u = static_cast<double>(c) / cycles, w = u * u * (3.0 - 2.0 * u);
      for (std::size_t i = 0; i < targets.size(); ++i) targets[i] = from[i] + w * (to[i] - from[i]);
      session.step(control.commands(targets, session.state().joint_angle));
      if (trainer) trainer->drain();
    }
  };


  // place the robot at the start pose, upright: the trainer's reset where the server offers it
  // (every joint at zero, as after creation), else joints to the standing pose first and then
  // the trainer's move (any rcssserver3d) or the agent's own beam (before kick-off only)
  // the server tells an agent its number a cycle or two after (init); the trainer's reset and
  // move address the robot by it, so wait for it (a trial right after connecting would
  // otherwise move nobody and start wherever the server dropped the robot)
  if (session.options().unum == 0) {
    const std::vector<proto::HingeCommand> none;
    for (int c = 0; c < 25 && !session.state().unum; ++c) session.step(none);
    if (!session.state().unum) {
      result.error = "the server has not told this agent its uniform number after 25 cycles";
      return result;
    }
  }
  const proto::Side side = session.state().side.value_or(proto::Side::left);
  const int unum = session.state().unum.value_or(session.options().unum);
  // the monitor's move and reset measure the yaw from +y; the walk's heading from +x
  const double heading = options.start_heading + draws.heading;
  const double monitor_yaw = heading - std::numbers::pi / 2;
  std::fill(targets.begin(), targets.end(), 0.0);
  if (trainer && trainer->supports_reset()) {
    proto::AgentCommand reset;
    reset.unum = unum;
    reset.team = side;
    reset.reset = proto::AgentReset{options.start_x, options.start_y, monitor_yaw};
    trainer->send({reset});
    // the reset reaches the world on another connection: hold every motor still until the
    // perception shows it (all joints at zero), so every trial starts from the same state
    const std::vector<proto::HingeCommand> still = control.commands(targets, targets);
    auto at_zero = [&] {
      for (double q : session.state().joint_angle)
        if (std::abs(q) > 1e-3) return false;
      return true;
    };
    for (int c = 0; c < 50 && !at_zero(); ++c) session.step(still);
    session.step(still);
    control.reset();
    go_to_stand(options.prepare);
  } else if (trainer) {
    go_to_stand(options.prepare);
    proto::AgentCommand move;
    move.unum = unum;
    move.team = side;
    move.move = proto::AgentMove{{options.start_x, options.start_y, stand.torso.z() + 0.005}, monitor_yaw};
    trainer->send({move});
    session.step(control.commands(targets, session.state().joint_angle));
  } else {
    go_to_stand(options.prepare);
    std::vector<proto::Command> beam{proto::BeamCommand{options.start_x, options.start_y, heading}};
    const auto hinges = control.commands(targets, session.state().joint_angle);
    beam.insert(beam.end(), hinges.begin(), hinges.end());
    session.step(beam);
  }

  // settle, then take the start from fresh ground truth (and the attitude of the still robot)
  const double placed_at = session.state().time;
  hold_stand(options.settle + draws.delay);
  for (int c = 0; c < 6 && session.state().ground_truth_time <= placed_at + kCycle; ++c) hold_stand(kCycle);
  session.estimator().level_from_accelerometer();
  const auto start = session.estimator().torso_xy();
  if (!start) {
    result.error = "the server sends no ground truth (mypos): start gaitswarm-sim with --sense-mypos";
    return result;
  }
  result.start = *start;

  // walk
  TrialRecord record;
  record.start = *start;
  const auto ds_starts = engine->double_support_starts();
  std::size_t next_ds = 0;
  const double t0 = session.state().time;
  result.server_clock = session.state().server_time;
  double t = 0.0;
  control.reset();
  std::array<std::string, 12> names;
  for (std::size_t k = 0; k < 12; ++k) names[k] = std::string(walk::leg_joint_names[k]);
  DiagnosticsRecorder diag(names);
  std::deque<std::pair<double, std::array<double, 12>>> sent;  // (time meant for, clamped targets)
  std::array<double, 12> last_sent{}, plan_q{};
  bool have_sent = false, have_plan = false, nudged = false;
  double clock_nudge = 0.0;  // Nudge::Kind::clock and Perturbation::clock_step, s
  bool clock_stepped = false;
  std::mt19937_64 jitter_rng(draws.jitter_seed);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  double plan_t = 0.0;
  record.feasible = result.feasible;
  record.plan_outside = result.plan_outside;
  record.plan_zmp_miss = result.plan_zmp_miss;
  while (t < options.duration - 1e-9) {
    const RobotState& s = session.state();
    t = s.time - t0 + clock_nudge;
    if (options.observer) options.observer(session, t);

    // what the plan expects now (and how fast it moves the legs), and what the robot measures
    const walk::WalkTargets now = engine->targets_at(t);
    if (have_plan && t > plan_t + 1e-9) {
      for (std::size_t k = 0; k < 12; ++k)
        record.plan_speed = std::max(record.plan_speed, std::abs(now.joints[k] - plan_q[k]) / (t - plan_t) /
                                                            type.joints[idx[k]].max_speed);
    }
    plan_q = now.joints;
    plan_t = t;
    have_plan = true;
    const MeasuredLegs legs = measure_legs(geometry, idx, s);
    const Eigen::Matrix3d level = session.estimator().levelling();
    const auto zm = zmp_measured(s, legs, feet, level);
    const Eigen::Vector2d ze = plan_to_torso(now, engine->expected_zmp(t));
    if (zm) {
      record.zmp_measured.push_back(*zm);
      record.zmp_expected.push_back(ze);
    }
    diag.zmp(zm, ze);
    diag.attitude(s.pitch, s.roll, gait.torso_pitch);
    if (next_ds < ds_starts.size() && t >= ds_starts[next_ds]) {
      const Eigen::Vector3d com = level * geometry.com(legs.left, legs.right);
      const double feet_x = 0.5 * ((level * legs.left_sole.translation()).x() + (level * legs.right_sole.translation()).x());
      record.shake_xf.push_back(com.x() - feet_x);
      while (next_ds < ds_starts.size() && t >= ds_starts[next_ds]) ++next_ds;
    }
    result.steps = 0;
    for (const auto& st : engine->footsteps().steps)
      if (st.lift <= t) ++result.steps;

    // tracking: the measured legs against the targets that were meant for this instant
    std::array<double, 12> measured{};
    for (std::size_t k = 0; k < 12; ++k) measured[k] = s.joint_angle[idx[k]];
    while (!sent.empty() && sent.front().first < t - 0.5 * kCycle) sent.pop_front();
    TraceSample sample;
    if (!sent.empty() && std::abs(sent.front().first - t) <= 0.5 * kCycle) {
      std::array<bool, 12> sat{}, clamp{};
      for (std::size_t k = 0; k < 12; ++k) {
        sat[k] = control.saturated().size() > idx[k] && control.saturated()[idx[k]];
        clamp[k] = control.clamped().size() > idx[k] && control.clamped()[idx[k]];
      }
      diag.track(measured, sent.front().second, sat, clamp);
      sample.target = sent.front().second;
    }

    // slip: the stance sole in the world from fresh ground truth and the leg kinematics
    if (now.phase == walk::SupportPhase::single_support && s.ground_truth_time == s.time) {
      if (const auto torso = session.estimator().torso_xy()) {
        const Eigen::Isometry3d& sole = now.support == walk::Side::left ? legs.left_sole : legs.right_sole;
        const Eigen::Vector2d rel = (level * sole.translation()).head<2>();
        diag.stance(now.step, *torso + Eigen::Rotation2Dd(s.heading.value_or(heading)) * rel);
      }
    }
    if (session.estimator().fallen()) {
      record.fell = true;
      break;
    }

    // the targets one latency ahead, with the sensor feedback (and the nudge, in its cycle)
    const bool nudge_now = options.nudge.kind != Nudge::Kind::none && !nudged && t >= options.nudge.at - 1e-9;
    nudged = nudged || nudge_now;
    if (nudge_now && options.nudge.kind == Nudge::Kind::clock) clock_nudge += options.nudge.size;  // from the next cycle on
    if (draws.clock_at >= 0.0 && !clock_stepped && t >= draws.clock_at) {
      clock_nudge += draws.clock_step;
      clock_stepped = true;
    }
    Eigen::Vector2d com_error = Eigen::Vector2d::Zero();
    walk::WalkTargets cmd =
        walk_command(*engine, now, t, gait, geometry, idx, arms, session, options.keep_trace ? &com_error : nullptr);
    if (draws.jolt_start >= 0.0 && t >= draws.jolt_start && t < draws.jolt_start + options.perturb.jolt_length) {
      for (std::size_t base : {std::size_t{0}, std::size_t{6}}) {
        cmd.joints[base + 2] += draws.jolt_pitch;
        cmd.joints[base + 1] += draws.jolt_roll;
      }
    }
    diag.reach(cmd.reachable, cmd.within_limits);
    set_targets(cmd);
    auto hinges = control.commands(targets, s.joint_angle);
    if (nudge_now && options.nudge.kind == Nudge::Kind::command)
      for (auto& h : hinges) h.velocity *= 1.0 + options.nudge.size;
    Eigen::Vector3d gyro_nudge = Eigen::Vector3d::Zero();
    if (nudge_now && options.nudge.kind == Nudge::Kind::gyro) gyro_nudge += Eigen::Vector3d(options.nudge.size, options.nudge.size, 0.0);
    if (options.perturb.gyro_jitter > 0.0)
      for (int k = 0; k < 3; ++k) gyro_nudge[k] += options.perturb.gyro_jitter * jitter(jitter_rng);
    if (!gyro_nudge.isZero()) session.estimator().nudge_next_gyro(gyro_nudge);
    session.step(hinges);
    if (trainer) trainer->drain();

    // what was sent, for the tracking error when its time comes, and its rate
    std::array<double, 12> clamped{};
    for (std::size_t k = 0; k < 12; ++k) clamped[k] = control.clamp_target(idx[k], targets[idx[k]]);
    if (have_sent) {
      std::array<double, 12> rate{};
      for (std::size_t k = 0; k < 12; ++k) rate[k] = (clamped[k] - last_sent[k]) / kCycle;
      diag.rates(rate);
    }
    last_sent = clamped;
    have_sent = true;
    sent.emplace_back(t + gait.lead, clamped);
    if (options.keep_trace) {
      sample.t = t;
      sample.measured = measured;
      sample.pitch = s.pitch;
      sample.roll = s.roll;
      sample.zmp_expected = ze;
      if (zm) sample.zmp_measured = *zm;
      sample.com_error = com_error;
      sample.phase = now.phase == walk::SupportPhase::single_support ? 2 : now.phase == walk::SupportPhase::double_support ? 1 : 0;
      result.trace.push_back(sample);
    }
  }
  result.walked = t;

  // the end point: the latest ground truth (at most two cycles old)
  const double walk_end = session.state().time;
  for (int c = 0; c < 3 && session.state().ground_truth_time < walk_end - 1e-9; ++c)
    session.step(control.commands(targets, session.state().joint_angle));
  record.end = session.estimator().torso_xy().value_or(record.start);
  result.end = record.end;
  result.fell = record.fell;
  result.x_f = record.shake_xf;
  result.plan_speed = record.plan_speed;
  result.terms = score(record, options.fitness);
  result.speed = result.walked > 0.0 ? result.terms.f_dis / result.walked : 0.0;
  result.diagnostics = diag.finish(std::abs(request.forward) / step_time);
  result.cycles = session.cycles() - first_cycle;
  result.clock_irregular = session.state().clock_irregular - irregular0;
  return result;
}

bool stand_still(AgentSession& session, Trainer* trainer, const walk::GaitParams& gait, const TrialOptions& placement,
                 double seconds, const std::function<bool(const AgentSession&)>& each_cycle) {
  // place and settle: a trial that walks for one cycle on the spot
  TrialOptions place = placement;
  place.duration = kCycle;
  place.request = walk::StepRequest{0.0, 0.0, 0.0};
  const TrialResult placed = run_trial(session, trainer, gait, place);
  if (!placed.error.empty()) throw std::runtime_error(placed.error);

  // hold the standing pose
  const model::RobotType& type = session.robot_type();
  const walk::WalkOptions walk_options = walk_timing(placement.walk, gait, placement.start_hold, placement.start_shift);
  const auto stand = walk::standing_pose(gait, walk::LegGeometry::from_model(type), walk_options);
  const auto idx = leg_indices(type);
  const auto arms = arm_indices(type);
  std::vector<double> targets(type.joints.size(), 0.0);
  for (std::size_t k = 0; k < 12; ++k) targets[idx[k]] = stand.joints[k];
  for (std::size_t a = 0; a < 2; ++a)
    if (arms[a] >= 0) targets[static_cast<std::size_t>(arms[a])] = stand.arms[a];
  JointController control(type, walk_control(placement.control, gait, placement.kp));
  const double t0 = session.state().time;
  while (seconds <= 0.0 || session.state().time - t0 < seconds - 1e-9) {
    if (each_cycle && !each_cycle(session)) break;
    if (session.estimator().fallen()) return false;
    session.step(control.commands(targets, session.state().joint_angle));
    if (trainer) trainer->drain();
  }
  return !session.estimator().fallen();
}

}  // namespace gs::agent
