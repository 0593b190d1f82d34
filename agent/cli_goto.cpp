// `gaitswarm-agent goto`: the walk-to-target behaviour of the omnidirectional walk (paper §4.3,
// Table 3): one NAO placed at a start pose walks to a target point, steering by turning steps
// (up to the gait's S_theta), lateral steps (up to D_lat) and forward steps (up to Ds). Prints
// the time taken and the path.
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "agent/cli.hpp"
#include "agent/cli_common.hpp"
#include "agent/runtime/goto_walk.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"
#include "common/log.hpp"
#include "common/units.hpp"

namespace gs::agent {
namespace {

namespace po = boost::program_options;
constexpr double kDeg = units::deg;

nlohmann::json sample_json(const runtime::GotoSample& s) {
  return {{"t", s.t},
          {"x", s.xy.x()},
          {"y", s.xy.y()},
          {"heading_deg", s.heading / kDeg},
          {"distance", s.distance},
          {"leg", s.leg},
          {"forward", s.request.forward},
          {"lateral", s.request.lateral},
          {"turn_deg", s.request.turn / kDeg}};
}

nlohmann::json via_json(const runtime::GotoOptions& o) {
  nlohmann::json v = nlohmann::json::array();
  for (const auto& p : o.via) v.push_back({p.x(), p.y()});
  return v;
}

nlohmann::json summary_json(const runtime::GotoResult& r, const runtime::GotoOptions& o) {
  nlohmann::json j{{"summary", true},
                   {"reached", r.reached},
                   {"fell", r.fell},
                   {"time", r.time},
                   {"walked", r.walked},
                   {"speed", r.speed()},
                   {"start_distance", r.start_distance},
                   {"start_bearing_deg", r.start_bearing / kDeg},
                   {"path_length", r.path_length},
                   {"course_length", r.course_length},
                   {"deviation", r.deviation},
                   {"via_times", r.via_times},
                   {"end_distance", r.end_distance},
                   {"end_heading_deg", r.end_heading / kDeg},
                   {"steps", r.steps},
                   {"walks", r.walks},
                   {"start", {r.start.x(), r.start.y()}},
                   {"end", {r.end.x(), r.end.y()}},
                   {"target", {o.target.x(), o.target.y()}},
                   {"via", via_json(o)},
                   {"x_f", r.x_f}};
  if (o.face) {
    j["face_deg"] = *o.face / kDeg;
    j["faced"] = r.faced;
  }
  if (o.stop_radius) {
    j["stop_radius"] = *o.stop_radius;
    j["stopped"] = r.stopped;
  }
  if (!r.error.empty()) j["error"] = r.error;
  return j;
}

}  // namespace

int run_goto(const std::vector<std::string>& args) {
  po::options_description opts(
      "usage: gaitswarm-agent goto --target X Y [--gait FILE] [options]\n\n"
      "Walks one NAO to a target point with the omnidirectional walk: places it at (--x, --y) facing\n"
      "--heading, lets it settle, then steers every step (turns up to the gait's S_theta, lateral steps\n"
      "up to D_lat when close, forward up to Ds) until the torso is within --arrive-radius of the target.\n"
      "A course: --via X Y (repeated, in order) are points walked through on the way, without slowing or\n"
      "stopping (each is passed within --via-radius). Negative numbers work as they are: --target 7.5 -3.\n"
      "Prints the time taken and the path: a line per simulated second and a summary, or with --json one\n"
      "JSON object per cycle and a last one with \"summary\": true (time, speed = the course's length /\n"
      "time, path length, deviation = the largest distance from the course's straight legs, the time each\n"
      "via point was passed, steps, x_f of Eq. 21 at each double support). --out FILE writes the path as CSV.\n"
      "The server must send ground truth (gaitswarm-sim --sense-mypos). Exit 3 when the target was not\n"
      "reached, or with --face not faced, or with --stop-radius not stopped there (fell, or --max-time\n"
      "ran out).\n\noptions");
  opts.add_options()("help,h", "show this help")
      ("target", po::value<std::vector<double>>()->multitoken()->composing()->required(), "the target point X Y on the field, m")
      ("via", po::value<std::vector<double>>()->multitoken()->composing(),
       "a point X Y walked through before the target (repeat --via for a course, in order), m")
      ("via-radius", po::value<double>()->default_value(runtime::GotoOptions{}.via_radius),
       "a via point is passed within this distance, m")
      ("speedup", po::value<double>()->default_value(runtime::GotoOptions{}.speedup),
       "the forward step grows by at most this fraction of Ds a step (after a corner or a turn); 0: at once")
      ("face", po::value<double>(),
       "at the target, turn in place to face this heading, degrees (0 faces +x); a target at the start "
       "point turns on the spot")
      ("stop-radius", po::value<double>(),
       "end standing within this distance of the target, m: if the walk closed farther away, small steps "
       "from the stand walk it back onto the point (0.1: a stop on a point; without it the walk ends where "
       "its closing step puts it, 0.1-0.2 m from the target at the default --arrive-radius)")
      ("gait", po::value<std::string>()->default_value("default"), "gait parameters: a preset or a JSON file (a best.json works)")
      ("x", po::value<double>()->default_value(-7.5), "start position x, m")
      ("y", po::value<double>()->default_value(0.0), "start position y, m")
      ("heading", po::value<double>()->default_value(0.0), "start heading, degrees (0 faces +x)")
      ("settle", po::value<double>()->default_value(2.0), "standing still at the start before walking, s")
      ("max-time", po::value<double>()->default_value(120.0), "give up after this much walking, s")
      ("arrive-radius", po::value<double>()->default_value(runtime::SteerOptions{}.arrive_radius), "arrived within this distance, m")
      ("turn-gain", po::value<double>()->default_value(runtime::SteerOptions{}.turn_gain), "fraction of the heading error turned per step")
      ("min-forward", po::value<double>()->default_value(runtime::SteerOptions{}.min_forward), "forward step while turning, fraction of Ds")
      ("lateral-range", po::value<double>()->default_value(runtime::SteerOptions{}.lateral_range),
       "closer than this, step onto the target without turning (lateral steps), m; 0: never")
      ("slow-time", po::value<double>()->default_value(runtime::SteerOptions{}.slow_time),
       "the walk slows down over its last this many seconds at full speed before the target (the forward "
       "step shrinks with the distance, down to --slow-min of Ds), so it stops from a slow step, s; 0: never")
      ("slow-min", po::value<double>()->default_value(runtime::SteerOptions{}.slow_min),
       "the smallest forward step of the slow-down, fraction of Ds")
      ("steps-ahead", po::value<int>()->default_value(runtime::GotoOptions{}.steps_ahead),
       "steps of each request planned beyond the committed ones (the CoM plan's horizon)")
      ("kp", po::value<double>(), "joint controller gain, 1/s (default: the gait's kp, as in a trial)")
      ("perturb-seed", po::value<std::uint64_t>()->default_value(0),
       "seed of the walk's start disturbances, as a trial's (0: none)")
      ("perturb-heading", po::value<double>()->default_value(3.0), "perturbed start heading: uniform in +-this, degrees")
      ("perturb-delay", po::value<double>()->default_value(0.5), "perturbed start: extra standing uniform in [0, this], s")
      ("perturb-gyro-jitter", po::value<double>()->default_value(0.0),
       "seeded noise on the GYR read each walk cycle, uniform in +-this, deg/s (0.01: the perceptor's last digit)")
      ("json", "print the path and the summary as JSON lines")
      ("out", po::value<std::string>(), "write the path as CSV to this file")
      ("no-trainer", "place the robot with beam instead of the monitor port's trainer commands")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, off");
  add_session_options(opts);
  add_monitor_log_options(opts);
  po::variables_map vm;
  if (int rc = parse_subcommand("goto", opts, args, vm); rc >= 0) return rc;
  if (vm["target"].as<std::vector<double>>().size() != 2) {
    std::cerr << "gaitswarm-agent goto: --target takes two numbers, X Y\n(see gaitswarm-agent goto --help)\n";
    return 1;
  }
  auto log = gs::log::get("agent");
  try {
    const auto gait = load_gait(vm["gait"].as<std::string>());
    runtime::GotoOptions o;
    const auto target = vm["target"].as<std::vector<double>>();
    o.target = {target[0], target[1]};
    if (vm.count("via")) {
      const auto via = vm["via"].as<std::vector<double>>();
      if (via.size() % 2 != 0) throw std::invalid_argument("--via takes two numbers per point, X Y; got " + std::to_string(via.size()));
      for (std::size_t i = 0; i < via.size(); i += 2) o.via.emplace_back(via[i], via[i + 1]);
    }
    o.via_radius = vm["via-radius"].as<double>();
    o.speedup = vm["speedup"].as<double>();
    if (vm.count("face")) o.face = vm["face"].as<double>() * kDeg;
    if (vm.count("stop-radius")) o.stop_radius = vm["stop-radius"].as<double>();
    o.start_x = vm["x"].as<double>();
    o.start_y = vm["y"].as<double>();
    o.start_heading = vm["heading"].as<double>() * kDeg;
    o.settle = vm["settle"].as<double>();
    o.max_time = vm["max-time"].as<double>();
    o.steer.arrive_radius = vm["arrive-radius"].as<double>();
    o.steer.turn_gain = vm["turn-gain"].as<double>();
    o.steer.min_forward = vm["min-forward"].as<double>();
    o.steer.lateral_range = vm["lateral-range"].as<double>();
    o.steer.slow_time = vm["slow-time"].as<double>();
    o.steer.slow_min = vm["slow-min"].as<double>();
    o.steps_ahead = vm["steps-ahead"].as<int>();
    if (vm.count("kp")) o.kp = vm["kp"].as<double>();
    o.perturb.seed = vm["perturb-seed"].as<std::uint64_t>();
    o.perturb.heading = vm["perturb-heading"].as<double>() * kDeg;
    o.perturb.delay = vm["perturb-delay"].as<double>();
    o.perturb.gyro_jitter = vm["perturb-gyro-jitter"].as<double>() * kDeg;
    o.validate();
    std::ofstream csv;
    if (vm.count("out")) {
      csv.open(vm["out"].as<std::string>());
      if (!csv) throw std::invalid_argument("--out: cannot write " + vm["out"].as<std::string>());
      csv << "t,x,y,heading_deg,distance,leg,forward,lateral,turn_deg\n";
    }
    const bool json = vm.count("json") > 0;
    const auto record = recorder_options(vm);  // before connecting: a bad flag is said at once

    runtime::AgentSession session(session_options(vm));
    std::optional<runtime::Trainer> trainer;
    if (monitor_port(vm)) trainer.emplace(vm["host"].as<std::string>(), monitor_port(vm), std::chrono::seconds(3));
    // the walk goes through the recorder when --monitor-log is given
    std::optional<runtime::MonitorRecorder> recorder;
    if (record) recorder.emplace(session, *record);
    runtime::RobotLink& robot = recorder ? static_cast<runtime::RobotLink&>(*recorder) : session;
    double next_line = 0.0;
    const runtime::GotoResult r = runtime::walk_to(robot, trainer ? &*trainer : nullptr, gait, o, [&](const runtime::GotoSample& s) {
      if (csv.is_open())
        csv << s.t << ',' << s.xy.x() << ',' << s.xy.y() << ',' << s.heading / kDeg << ',' << s.distance << ','
            << s.leg << ',' << s.request.forward << ',' << s.request.lateral << ',' << s.request.turn / kDeg << '\n';
      if (json) {
        std::cout << sample_json(s).dump() << '\n';
      } else if (s.t >= next_line - 1e-9) {
        std::printf("t %6.2f s  at (%7.3f, %7.3f)  heading %7.2f deg  %6.3f m to go  step fwd %.3f lat %+.3f turn %+.2f deg\n",
                    s.t, s.xy.x(), s.xy.y(), s.heading / kDeg, s.distance, s.request.forward, s.request.lateral,
                    s.request.turn / kDeg);
        next_line += 1.0;
      }
    });
    SessionNotes().log(*log, session.notes());
    if (recorder) log_recording(*log, *recorder, vm["monitor-log"].as<std::string>());
    if (!r.error.empty()) {
      log->error("goto: {}", r.error);
      if (json) std::cout << summary_json(r, o).dump() << std::endl;
      return 2;
    }
    if (json) {
      std::cout << summary_json(r, o).dump() << std::endl;
    } else if (r.reached) {
      std::printf("reached (%.2f, %.2f) in %.2f s: %.2f m at %.3f m/s (start bearing %.1f deg), path %.2f m, %d steps, "
                  "at most %.2f m off the course\n",
                  o.target.x(), o.target.y(), r.time, r.course_length, r.speed(), r.start_bearing / kDeg,
                  r.path_length, r.steps, r.deviation);
    } else {
      std::printf("did not reach (%.2f, %.2f): %s after %.2f s, %.2f m to go\n", o.target.x(), o.target.y(),
                  r.fell ? "fell" : "out of time", r.time, r.path.empty() ? r.start_distance : r.path.back().distance);
    }
    if (!json && o.face && r.reached && !r.faced)
      std::printf("did not face %.1f deg: %s at %.1f deg\n", *o.face / kDeg, r.fell ? "fell" : "out of time",
                  r.end_heading / kDeg);
    if (!json && o.stop_radius && r.reached && !r.stopped)
      std::printf("did not stop within %.2f m of the target: %s %.3f m from it\n", *o.stop_radius,
                  r.fell ? "fell" : "out of time", r.end_distance);
    return r.reached && (!o.face || r.faced) && (!o.stop_radius || r.stopped) ? 0 : 3;
  } catch (const std::exception& e) {
    log->error("goto: {}", e.what());
    return 2;
  }
}

}  // namespace gs::agent
