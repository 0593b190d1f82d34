#include "agent/runtime/trial.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "agent/runtime/goto_steer.hpp"
#include "agent/runtime/walk_controller.hpp"
#include "agent/runtime/walk_measures.hpp"
#include "common/units.hpp"

namespace gs::agent::runtime {
namespace {

// a trial's line: the request that steers from `from` toward the point `hold.lookahead` ahead of
// its projection on the line through `start` along `heading` (goto's rule, forward `forward` at most)
walk::StepRequest hold_line_request(const walk::Pose2& from, const Eigen::Vector2d& start, double heading,
                                    double forward, const LineHold& hold, const walk::GaitParams& gait) {
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  const double along = (Eigen::Vector2d(from.x, from.y) - start).dot(dir);
  const Eigen::Vector2d aim = start + (along + hold.lookahead) * dir;
  walk::GaitParams g = gait;
  g.step_length = forward;
  SteerOptions through;  // toward a point that moves on with the robot: no arrival, no slowing, no side steps
  through.turn_gain = hold.turn_gain;
  through.lateral_range = 0.0;
  through.slow_time = 0.0;
  through.arrive_radius = 1e-6;
  return steer(from, aim, g, through).request;
}

}  // namespace

void TrialOptions::validate() const {
  if (!(duration > 0.0 && duration <= 600.0))
    throw std::invalid_argument("trial option duration = " + std::to_string(duration) + " must be in (0, 600] s");
  WalkSetup::validate("trial");
  if (hold_line) {
    if (!(hold_line->lookahead >= 0.2 && hold_line->lookahead <= 20.0))
      throw std::invalid_argument("trial option hold_line.lookahead = " + std::to_string(hold_line->lookahead) +
                                  " must be in [0.2, 20] m");
    if (!(hold_line->turn_gain > 0.0 && hold_line->turn_gain <= 1.0))
      throw std::invalid_argument("trial option hold_line.turn_gain = " + std::to_string(hold_line->turn_gain) +
                                  " must be in (0, 1]");
    if (request.lateral != 0.0 || request.turn != 0.0 || request.forward <= 0.0)
      throw std::invalid_argument("trial option hold_line holds a straight forward walk: the request's lateral and turn "
                                  "must be 0 and its forward > 0");
  }
  fitness.validate();
  perturb.validate();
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
    scale = units::deg;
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


TrialResult run_trial(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait,
                      const TrialOptions& options) {
  options.validate();
  TrialResult result;
  const long first_cycle = robot.cycles();
  const long irregular0 = robot.state().clock_irregular;
  const model::RobotType& type = robot.robot_type();
  const PerturbDraws draws = draw_perturbation(options.perturb, options.duration);

  // the walk: enough steps to fill the trial, then the closing step
  walk::StepRequest request = options.request;
  if (std::isnan(request.forward)) request.forward = gait.step_length;
  const double step_time = gait.step_period + gait.double_support;
  const int steps = static_cast<int>(std::ceil((options.duration + gait.lead) / step_time)) + 2;
  std::optional<WalkController> controller;
  std::optional<WalkDriver> driver;
  try {
    options.control_for(gait).validate();
    driver.emplace(robot, trainer, gait, options);
    controller.emplace(gait, driver->geometry(), driver->timing());
    controller->begin(request, steps);
  } catch (const std::invalid_argument& e) {
    result.error = std::string("gait rejected: ") + e.what();
    result.fell = true;
    result.terms.f_falling = options.fitness.fall_penalty;
    result.terms.F = -options.fitness.fall_penalty;
    return result;
  }
  walk::WalkEngine* engine = &controller->engine();
  result.feasible = engine->feasibility().feasible;
  result.infeasible_reason = engine->feasibility().reason;
  const PlanCheck plan = check_plan(*engine, options.duration);
  result.plan_outside = plan.outside;
  result.plan_zmp_miss = plan.zmp_miss;
  // the check planned the CoM over the whole trial, which commits every step of it: a trial that
  // re-plans its steps walks a fresh plan (the paper's trial keeps the one checked: the same walk)
  if (options.hold_line) {
    controller->begin(request, steps);
    engine = &controller->engine();
  }
  const walk::LegGeometry& geometry = driver->geometry();
  ZmpMeasure zmp(type, geometry);

  // place and settle (the drawn heading and extra standing are the perturbation's)
  const double heading = options.start_heading + draws.heading;
  const Placed placed = place_robot(*driver, options, heading, options.settle + draws.delay);
  if (!placed.error.empty()) {
    result.error = placed.error;
    return result;
  }
  result.start = placed.start;
  if (options.on_plan) options.on_plan(engine->footsteps(), placed.start, heading);

  // walk: the driver steps the robot, the measurements observe each cycle
  const auto& idx = driver->legs();
  JointController& control = driver->control();
  TrialRecord record;
  record.start = placed.start;
  record.feasible = result.feasible;
  record.plan_outside = result.plan_outside;
  record.plan_zmp_miss = result.plan_zmp_miss;
  PlanRate plan_rate(type, idx);
  ShakeMeasure shake(geometry, engine->double_support_starts());
  std::array<std::string, 12> names;
  for (std::size_t k = 0; k < 12; ++k) names[k] = std::string(walk::leg_joint_names[k]);
  DiagnosticsRecorder diag(names);
  const double t0 = robot.state().time;
  result.server_clock = robot.state().server_time;
  double t = 0.0;
  control.reset();
  std::array<double, 12> last_sent{};
  bool have_sent = false, nudged = false;
  double clock_nudge = 0.0;  // Nudge::Kind::clock and Perturbation::clock_step, s
  bool clock_stepped = false;
  GyroJitter jitter(options.perturb, draws);
  while (t < options.duration - 1e-9) {
    const RobotState& s = robot.state();
    t = s.time - t0 + clock_nudge;
    if (options.observer) options.observer(robot, t);

    // what the plan expects now, what the robot measures, and the measurements' look at both
    const walk::WalkTargets now = controller->observe(t, s.heading);
    const MeasuredLegs legs = measure_legs(geometry, idx, s);
    const Eigen::Matrix3d level = robot.estimator().levelling();
    const WalkCycle cycle{t, s, now, legs, level};
    plan_rate.observe(cycle);
    const ZmpMeasure::Sample z = zmp.observe(cycle, engine->expected_zmp(t));
    diag.zmp(z.measured, z.expected);
    diag.attitude(s.pitch, s.roll, gait.torso_pitch);
    shake.observe(cycle);
    result.steps = controller->steps_lifted(t);

    // tracking: the measured legs against the targets that were meant for this instant
    std::array<double, 12> measured{};
    for (std::size_t k = 0; k < 12; ++k) measured[k] = s.joint_angle[idx[k]];
    TraceSample sample;
    if (const auto meant = driver->arriving(t)) {
      std::array<bool, 12> sat{}, clamp{};
      for (std::size_t k = 0; k < 12; ++k) {
        sat[k] = control.saturated().size() > idx[k] && control.saturated()[idx[k]];
        clamp[k] = control.clamped().size() > idx[k] && control.clamped()[idx[k]];
      }
      diag.track(measured, *meant, sat, clamp);
      sample.target = *meant;
    }

    // slip: the stance sole in the world from fresh ground truth and the leg kinematics
    if (now.phase == walk::SupportPhase::single_support && s.ground_truth_time == s.time) {
      if (const auto torso = robot.estimator().torso_xy()) {
        const Eigen::Isometry3d& sole = now.support == walk::Side::left ? legs.left_sole : legs.right_sole;
        const Eigen::Vector2d rel = (level * sole.translation()).head<2>();
        diag.stance(now.step, *torso + Eigen::Rotation2Dd(s.heading.value_or(heading)) * rel);
      }
    }
    if (robot.estimator().fallen()) {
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
    // the course: the paper's trial keeps its steps; one that holds its line steers each step
    if (options.hold_line && controller->step_due()) {
      const auto xy = robot.estimator().torso_xy();
      if (!xy || !s.heading) {
        result.error = "trial: hold_line needs the torso's position and heading from ground truth (mypos and myorien)";
        return result;
      }
      controller->decide(StepDecision::to(hold_line_request(controller->ahead(controller->steady(*xy)), placed.start,
                                                      options.start_heading, request.forward, *options.hold_line, gait),
                                    false));
    }
    Eigen::Vector2d com_error = Eigen::Vector2d::Zero();
    walk::WalkTargets cmd = driver->command(*engine, now, t, options.keep_trace ? &com_error : nullptr);
    if (draws.jolt_start >= 0.0 && t >= draws.jolt_start && t < draws.jolt_start + options.perturb.jolt_length) {
      for (std::size_t base : {std::size_t{0}, std::size_t{6}}) {
        cmd.joints[base + 2] += draws.jolt_pitch;
        cmd.joints[base + 1] += draws.jolt_roll;
      }
    }
    diag.reach(cmd.reachable, cmd.within_limits);
    Eigen::Vector3d gyro_nudge = Eigen::Vector3d::Zero();
    if (nudge_now && options.nudge.kind == Nudge::Kind::gyro) gyro_nudge += Eigen::Vector3d(options.nudge.size, options.nudge.size, 0.0);
    gyro_nudge += jitter.next();
    if (!gyro_nudge.isZero()) robot.estimator().nudge_next_gyro(gyro_nudge);
    const std::array<double, 12> clamped = driver->send(cmd, t, [&](std::vector<proto::HingeCommand>& hinges) {
      if (nudge_now && options.nudge.kind == Nudge::Kind::command)
        for (auto& h : hinges) h.velocity *= 1.0 + options.nudge.size;
    });

    // the rate of what was sent
    if (have_sent) {
      std::array<double, 12> rate{};
      for (std::size_t k = 0; k < 12; ++k) rate[k] = (clamped[k] - last_sent[k]) / kCycle;
      diag.rates(rate);
    }
    last_sent = clamped;
    have_sent = true;
    if (options.keep_trace) {
      sample.t = t;
      sample.measured = measured;
      sample.pitch = s.pitch;
      sample.roll = s.roll;
      sample.zmp_expected = z.expected;
      if (z.measured) sample.zmp_measured = *z.measured;
      sample.com_error = com_error;
      sample.phase = now.phase == walk::SupportPhase::single_support ? 2 : now.phase == walk::SupportPhase::double_support ? 1 : 0;
      result.trace.push_back(sample);
    }
  }
  result.walked = t;

  // the end point: the latest ground truth (at most two cycles old)
  const double walk_end = robot.state().time;
  for (int c = 0; c < 3 && robot.state().ground_truth_time < walk_end - 1e-9; ++c) driver->step();
  record.end = robot.estimator().torso_xy().value_or(record.start);
  record.zmp_measured = zmp.measured();
  record.zmp_expected = zmp.expected();
  record.shake_xf = shake.x_f();
  record.plan_speed = plan_rate.worst();
  result.end = record.end;
  {
    const Eigen::Vector2d d = record.end - record.start;
    result.line_offset = -std::sin(options.start_heading) * d.x() + std::cos(options.start_heading) * d.y();
  }
  result.fell = record.fell;
  result.x_f = record.shake_xf;
  result.plan_speed = record.plan_speed;
  result.terms = score(record, options.fitness);
  result.speed = result.walked > 0.0 ? result.terms.f_dis / result.walked : 0.0;
  result.diagnostics = diag.finish(std::abs(request.forward) / step_time);
  result.cycles = robot.cycles() - first_cycle;
  result.clock_irregular = robot.state().clock_irregular - irregular0;
  return result;
}

bool stand_still(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait, const WalkSetup& placement,
                 double seconds, const std::function<bool(const RobotLink&)>& each_cycle) {
  std::optional<WalkDriver> driver;
  try {
    gait.validate();
    placement.control_for(gait).validate();
    driver.emplace(robot, trainer, gait, placement);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("gait rejected: ") + e.what());
  }
  const Placed placed = place_robot(*driver, placement, placement.start_heading, placement.settle);
  if (!placed.error.empty()) throw std::runtime_error(placed.error);

  // hold the standing pose
  driver->aim(driver->stand());
  const double t0 = robot.state().time;
  while (seconds <= 0.0 || robot.state().time - t0 < seconds - 1e-9) {
    if (each_cycle && !each_cycle(robot)) break;
    if (robot.estimator().fallen()) return false;
    driver->step();
  }
  return !robot.estimator().fallen();
}

}  // namespace gs::agent::runtime
