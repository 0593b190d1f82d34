#include "agent/runtime/goto_walk.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "agent/runtime/walk_controller.hpp"
#include "agent/runtime/walk_driver.hpp"

namespace gs::agent::runtime {
namespace {
// the lateral share of the steps that turn in place or step back onto the target: at 0.5 of D_lat
// the omni gait fell in 1 of 8 seeded 90 deg turns on the spot, at 0.25 none of 10 (0 steps aside:
// none of 10 either, 0.13-0.23 m off the spot against 0.07-0.14)
constexpr double kLat = 0.25;
// the steps that bring the robot back onto the target step back by at most this share of Ds, and
// the walk closes once the torso is within kNear of stop_radius: stepping back at half of Ds, 4 of
// 20 seeded stops on a point fell (each after overshooting by a few cm and reversing)
constexpr double kBack = 0.2;
constexpr double kNear = 0.75;

// the distance from p to the segment a-b
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

// the distance from p to the course: the legs start -> via... -> target
double course_distance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& course) {
  double d = (p - course.front()).norm();
  for (std::size_t i = 1; i < course.size(); ++i) d = std::min(d, segment_distance(p, course[i - 1], course[i]));
  return d;
}

}  // namespace

void GotoOptions::validate() const {
  auto bad = [](const char* name, double v, const char* range) {
    throw std::invalid_argument(std::string("goto option ") + name + " = " + std::to_string(v) + " must be " + range);
  };
  if (!target.allFinite() || std::abs(target.x()) > 15.0 || std::abs(target.y()) > 10.0)
    throw std::invalid_argument("goto target (" + std::to_string(target.x()) + ", " + std::to_string(target.y()) +
                                ") is off the 30 m x 20 m field");
  for (std::size_t i = 0; i < via.size(); ++i)
    if (!via[i].allFinite() || std::abs(via[i].x()) > 15.0 || std::abs(via[i].y()) > 10.0)
      throw std::invalid_argument("goto via point " + std::to_string(i + 1) + " (" + std::to_string(via[i].x()) + ", " +
                                  std::to_string(via[i].y()) + ") is off the 30 m x 20 m field");
  if (via.size() > 1000) bad("via (points)", static_cast<double>(via.size()), "at most 1000");
  if (!(via_radius > 0.0 && via_radius <= 5.0)) bad("via_radius", via_radius, "in (0, 5] m");
  if (!(corner_angle >= 0.0 && corner_angle <= std::numbers::pi)) bad("corner_angle", corner_angle, "in [0, pi] rad");
  if (!(corner_min > 0.0 && corner_min <= 1.0)) bad("corner_min", corner_min, "in (0, 1]");
  if (!(speedup >= 0.0 && speedup <= 1.0)) bad("speedup", speedup, "in [0, 1]");
  if (face && !std::isfinite(*face)) bad("face", *face, "a finite heading");
  if (stop_radius && !(*stop_radius >= 0.02 && *stop_radius <= 5.0)) bad("stop_radius", *stop_radius, "in [0.02, 5] m");
  if (!(face_gain > 0.0 && face_gain <= 1.0)) bad("face_gain", face_gain, "in (0, 1]");
  if (!(face_tolerance > 0.0 && face_tolerance <= std::numbers::pi)) bad("face_tolerance", face_tolerance, "in (0, pi] rad");
  if (!(corner_slow_time >= 0.0 && corner_slow_time <= 10.0)) bad("corner_slow_time", corner_slow_time, "in [0, 10] s");
  WalkSetup::validate("goto");
  if (!(max_time > 0.0 && max_time <= 3600.0)) bad("max_time", max_time, "in (0, 3600] s");
  if (steps_ahead < 1 || steps_ahead > 50) bad("steps_ahead", steps_ahead, "in 1..50");
  steer.validate();
  perturb.validate();
  if (perturb.jolt > 0.0) bad("perturb.jolt", perturb.jolt, "0 (a trial's disturbance only)");
  if (perturb.clock_step > 0.0) bad("perturb.clock_step", perturb.clock_step, "0 (a trial's disturbance only)");
}

GotoResult walk_to(RobotLink& robot, TrainerLink* trainer, const walk::GaitParams& gait, const GotoOptions& options,
                   const std::function<void(const GotoSample&)>& each_sample) {
  options.validate();
  GotoResult result;
  std::optional<WalkDriver> driver;
  try {
    gait.validate();
    driver.emplace(robot, trainer, gait, options);
  } catch (const std::invalid_argument& e) {
    result.error = std::string("gait rejected: ") + e.what();
    return result;
  }
  const walk::LegGeometry& geometry = driver->geometry();
  const walk::WalkOptions& walk_options = driver->timing();

  // place and settle as a trial does (with the drawn heading and extra standing), then wait for
  // ground truth of this cycle
  const PerturbDraws draws = draw_perturbation(options.perturb, options.max_time);
  GyroJitter jitter(options.perturb, draws);
  const Placed placed =
      place_robot(*driver, options, options.start_heading + draws.heading, options.settle + draws.delay);
  if (!placed.error.empty()) {
    result.error = placed.error;
    return result;
  }
  if (robot.estimator().fallen()) {
    result.fell = true;
    result.error = "the robot fell while standing at the start";
    return result;
  }
  const double placed_at = robot.state().time;
  driver->aim(driver->stand());
  for (int c = 0; c < 6 && robot.state().ground_truth_time < placed_at - 1e-9; ++c) driver->step();
  // NOTE: the attitude was levelled from the accelerometer at the end of the settle (place_robot)
  // and is carried by the gyro since; levelling again here, with the joints just handed to the
  // walk, read a disturbed accelerometer (23 deg of roll) and made the feedback throw the robot
  auto measured = [&]() -> std::optional<walk::Pose2> {
    const auto xy = robot.estimator().torso_xy();
    const auto heading = robot.state().heading;
    if (!xy || !heading) return std::nullopt;
    return walk::Pose2{xy->x(), xy->y(), *heading};
  };
  const auto start = measured();
  if (!start) {
    result.error = "the server sends no ground truth (mypos and myorien): start gaitswarm-sim with --sense-mypos";
    return result;
  }
  result.start = {start->x, start->y};
  // the course: its legs for the deviation; the point walked to (leg) and how it is steered to (a
  // via point is walked through: no slow-down, no lateral stepping onto it, never closes there)
  std::vector<Eigen::Vector2d> course{result.start};
  course.insert(course.end(), options.via.begin(), options.via.end());
  course.push_back(options.target);
  std::size_t leg = 0;
  SteerOptions through = options.steer;
  through.slow_time = 0.0;
  through.lateral_range = 0.0;
  through.arrive_radius = 1e-6;
  auto aim = [&]() -> const Eigen::Vector2d& { return course[leg + 1]; };
  // a corner: where the course turns by more than corner_angle the walk slows down over its last
  // corner_slow_time s before the via point, as before a stop, to corner_min of Ds
  auto corner = [&](std::size_t k) {
    const Eigen::Vector2d in = course[k + 1] - course[k], out = course[k + 2] - course[k + 1];
    return std::atan2(std::abs(in.x() * out.y() - in.y() * out.x()), in.dot(out)) > options.corner_angle;
  };
  SteerOptions into_corner = through;
  into_corner.slow_time = options.corner_slow_time;
  into_corner.slow_min = options.corner_min;
  auto steer_to = [&](const walk::Pose2& pose) {
    if (leg < options.via.size()) return steer(pose, aim(), gait, corner(leg) ? into_corner : through);
    return steer(pose, options.target, gait, options.steer);
  };
  auto pass_via = [&](const walk::Pose2& pose, double when) {
    while (leg < options.via.size() && (Eigen::Vector2d(pose.x, pose.y) - aim()).norm() <= options.via_radius) {
      result.via_times.push_back(when);
      ++leg;
    }
  };
  const SteerCommand first = steer(*start, options.via.empty() ? options.target : options.via.front(), gait, options.steer);
  result.start_distance = first.distance;
  result.start_bearing = first.bearing_error;
  for (std::size_t i = 1; i < course.size(); ++i) result.course_length += (course[i] - course[i - 1]).norm();

  // walk: one walk from a stand at a time (the walk controller); each step re-steers the steps not
  // committed yet
  const double t0 = robot.state().time;
  double t = 0.0, walk_t0 = 0.0;
  WalkController controller(gait, geometry, walk_options, options.steps_ahead, options.speedup);
  int steps_before = 0;
  bool facing = false;  // at the target: turning in place to options.face, stepping onto it (stop_radius)
  // the walks at the target: `pose` faces options.face within tolerance (or none was asked), and
  // stands within `share` of stop_radius of the target (or none was asked)
  auto facing_ok = [&](const walk::Pose2& pose) {
    return !options.face || std::abs(walk::wrap_angle(*options.face - pose.theta)) <= options.face_tolerance;
  };
  auto near = [&](const walk::Pose2& pose, double share) {
    return !options.stop_radius ||
           (options.target - Eigen::Vector2d(pose.x, pose.y)).norm() <= share * *options.stop_radius;
  };
  auto at_goal = [&](const walk::Pose2& pose, double share) { return facing_ok(pose) && near(pose, share); };
  // the request of a walk at the target from `pose`: turn toward options.face (when set), and step
  // onto the target (its offset in the body frame, within half of Ds forward, kBack of it back and
  // kLat of D_lat: the feet slip as they turn)
  auto face_request = [&](const walk::Pose2& pose) {
    walk::StepRequest r;
    if (options.face)
      r.turn = std::clamp(options.face_gain * walk::wrap_angle(*options.face - pose.theta), -gait.turn_angle, gait.turn_angle);
    const Eigen::Vector2d to = options.target - Eigen::Vector2d(pose.x, pose.y);
    const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
    r.forward = std::clamp(c * to.x() + sn * to.y(), -kBack * gait.step_length, 0.5 * gait.step_length);
    r.lateral = std::clamp(-sn * to.x() + c * to.y(), -kLat * gait.lateral_step, kLat * gait.lateral_step);
    return r;
  };
  const bool finish = options.face || options.stop_radius;
  Eigen::Vector2d path_mark = Eigen::Vector2d::Zero();
  walk::SupportPhase last_phase = walk::SupportPhase::stand;
  walk::StepRequest shown;  // the latest request given to the walk (the samples')
  driver->control().reset();
  while (true) {
    const RobotState& s = robot.state();
    t = s.time - t0;
    const auto pose = measured();
    if (!pose) throw std::runtime_error("goto: ground truth of the pose stopped");

    // a new walk from the stand when there is none (or the last one closed short of the target)
    if (!controller.walking()) {
      if (t >= options.max_time) break;
      if (result.reached) {
        // at the target: done, or turn in place to the heading asked for and step onto the spot
        if (!finish || at_goal(*pose, 1.0)) break;
        facing = true;
        shown = face_request(*pose);
        controller.begin(shown, options.steps_ahead);
        walk_t0 = t;
        continue;
      }
      // from a stand a target left behind is turned to, not passed again
      pass_via(*pose, t);
      SteerCommand c = steer_to(*pose);
      if (c.passed) {
        SteerOptions turn_to = options.steer;
        turn_to.lateral_range = 0.0;
        c = steer(*pose, options.target, gait, turn_to);
      }
      shown = c.request;
      const bool stop = c.arrived || c.passed;
      controller.begin(stop ? walk::StepRequest{} : c.request, stop ? 0 : options.steps_ahead);
      walk_t0 = t;
    }
    const double tw = t - walk_t0;
    const walk::WalkTargets& now = controller.observe(tw, pose->theta);

    // the sample (once per cycle: a new walk starts in the cycle the last one ended), the arrival, a fall
    pass_via(*pose, t);
    GotoSample sample{t, {pose->x, pose->y}, pose->theta, (aim() - Eigen::Vector2d(pose->x, pose->y)).norm(),
                      static_cast<int>(leg), shown};
    result.deviation = std::max(result.deviation, course_distance(sample.xy, course));
    // the path's length counts moves of 25 cm or more (not the torso's sway from step to step)
    if (result.path.empty()) {
      path_mark = sample.xy;
    } else if ((sample.xy - path_mark).norm() >= 0.25) {
      result.path_length += (sample.xy - path_mark).norm();
      path_mark = sample.xy;
    }
    if (result.path.empty() || result.path.back().t < t) {
      result.path.push_back(sample);
      if (each_sample) each_sample(sample);
    }
    if (!result.reached && leg == options.via.size() && sample.distance <= options.steer.arrive_radius) {
      result.reached = true;
      result.time = t;
    }
    if (robot.estimator().fallen()) {
      result.fell = true;
      break;
    }

    // x_f at each double-support start
    if (now.phase == walk::SupportPhase::double_support && last_phase != walk::SupportPhase::double_support)
      result.x_f.push_back(measured_xf(geometry, measure_legs(geometry, driver->legs(), s), robot.estimator().levelling()));
    last_phase = now.phase;

    // each new step: steer the steps not committed yet from the pose the committed ones lead to
    if (controller.step_due()) {
      const walk::Pose2 steady = controller.steady({pose->x, pose->y});
      const walk::Pose2 ahead = controller.ahead(steady);
      pass_via(ahead, t);
      SteerCommand c = steer_to(ahead);
      // a short walk (a restart close to the target) is not closed inside its start ramp on the
      // strength of the plan: the ramp's steps are shares of the request, so it would close short
      // again and again (on rcssserver3d a square's last corner left the robot 0.28 m from its
      // end, and 24 walks from the stand did not get closer); it steps on from the measured pose
      if (c.arrived && !facing && now.step < walk_options.timing.ramp_steps + 2) {
        const SteerCommand m = steer_to(steady);
        if (!m.arrived && !m.passed) c = m;
      }
      if (facing) {
        // turning in place: close once the committed steps reach the heading and half of
        // stop_radius, but not within the start ramp (its steps are shares of the request: a walk
        // closed there makes no headway, and the next would do the same), unless the robot is
        // there already: stepping on the spot with tiny steps is what a fast gait holds worst; and
        // once it stands within kNear of stop_radius (a few cm more are not worth steps back and forth)
        c = SteerCommand{};
        c.request = face_request(ahead);
        c.arrived = (at_goal(ahead, 0.5) && (now.step >= walk_options.timing.ramp_steps + 2 || at_goal(steady, 0.5))) ||
                    (options.stop_radius && now.step >= 1 && at_goal(steady, kNear));
      }
      // speeding up again (after a corner or a turn) by at most speedup of Ds a step (not when
      // turning in place)
      if (c.arrived || c.passed || (result.reached && !facing) || t >= options.max_time) {
        controller.decide(StepDecision::close());
      } else if (controller.decide(StepDecision::to(c.request, !facing))) {
        shown = controller.request();
      }
    }

    // the walk's end: count its steps; stop when reached, else walk again
    if (controller.ended(tw)) {
      steps_before += static_cast<int>(controller.engine().footsteps().steps.size());
      controller.end();
      if ((result.reached && !finish) || t >= options.max_time) break;
      continue;
    }

    // the targets one latency ahead with the gait's feedback, as a trial sends them
    driver->aim(driver->command(controller.engine(), now, tw));
    if (jitter.active()) robot.estimator().nudge_next_gyro(jitter.next());
    driver->step();
  }
  result.walked = t;
  if (controller.walking()) steps_before += controller.steps_lifted(t - walk_t0);
  result.steps = steps_before;
  result.walks = controller.walks();
  if (!result.reached) result.time = t;
  if (const auto last = measured()) {
    result.end_heading = last->theta;
    result.end_distance = (options.target - Eigen::Vector2d(last->x, last->y)).norm();
    if (options.face && result.reached && !result.fell) result.faced = facing_ok(*last);
    if (options.stop_radius && result.reached && !result.fell) result.stopped = near(*last, 1.0);
  }
  result.end = result.path.empty() ? result.start : result.path.back().xy;
  return result;
}

}  // namespace gs::agent::runtime
