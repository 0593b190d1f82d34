// `gaitswarm-agent stand` and `gaitswarm-agent trial`: one NAO on a server, standing, or walking
// trials scored with the fitness of Eq. 19-23.
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "agent/cli.hpp"
#include "agent/cli_common.hpp"
#include "agent/cli_publish.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"
#include "common/formats.hpp"
#include "common/log.hpp"

namespace gs::agent {
namespace {

namespace po = boost::program_options;

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_signal(int) { g_interrupted = 1; }

nlohmann::json to_json(const runtime::TrialResult& r) {
  nlohmann::json j{{"f_dis", r.terms.f_dis},     {"f_zmp", r.terms.f_zmp},   {"f_shake", r.terms.f_shake},
                   {"f_falling", r.terms.f_falling}, {"F", r.terms.F},       {"speed", r.speed},
                   {"steps", r.steps},           {"fell", r.fell},           {"walked", r.walked},
                   {"feasible", r.feasible},     {"cycles", r.cycles},       {"plan_speed", r.plan_speed},
                   {"f_infeasible", r.terms.f_infeasible}, {"f_overspeed", r.terms.f_overspeed},
                   {"f_model", r.terms.f_model}, {"plan_outside", r.plan_outside}, {"plan_zmp_miss", r.plan_zmp_miss},       {"start", {r.start.x(), r.start.y()}},
                   {"end", {r.end.x(), r.end.y()}}, {"line_offset", r.line_offset}};
  if (!r.infeasible_reason.empty()) j["infeasible_reason"] = r.infeasible_reason;
  if (!r.error.empty()) j["error"] = r.error;
  j["server_clock"] = {{"start", r.server_clock}, {"irregular_steps", r.clock_irregular}};
  j["x_f"] = r.x_f;
  j["diagnostics"] = to_json(r.diagnostics);
  formats::stamp(j, formats::Kind::trial);
  return j;
}

// one CSV row per walk cycle: time, phase, attitude, ZMPs, CoM error, then target and measured
// angle of every leg joint (rad, m)
void write_trace(const std::string& path, const std::vector<runtime::TraceSample>& trace) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("--trace: cannot write " + path);
  out << "t,phase,pitch,roll,zmp_expected_x,zmp_expected_y,zmp_measured_x,zmp_measured_y,com_error_x,com_error_y";
  for (const auto n : walk::leg_joint_names) out << ",target_" << n << ",measured_" << n;
  out << "\n";
  out.precision(17);  // every digit: traces of two runs are compared (scripts/experiments/walk-divergence.py)
  for (const auto& s : trace) {
    out << s.t << "," << s.phase << "," << s.pitch << "," << s.roll << "," << s.zmp_expected.x() << ","
        << s.zmp_expected.y() << "," << s.zmp_measured.x() << "," << s.zmp_measured.y() << "," << s.com_error.x() << ","
        << s.com_error.y();
    for (std::size_t k = 0; k < 12; ++k) out << "," << s.target[k] << "," << s.measured[k];
    out << "\n";
  }
}

}  // namespace

int run_stand(const std::vector<std::string>& args) {
  po::options_description opts(
      "usage: gaitswarm-agent stand [options]\n\n"
      "Connects one NAO, places it at (--x, --y) and holds the walk's standing pose, printing a status line\n"
      "each simulated second (time, torso height, tilt, foot forces). Stops after --duration simulated\n"
      "seconds (0: until Ctrl-C) or when the robot falls (exit 3).\n\noptions");
  opts.add_options()("help,h", "show this help")
      ("gait", po::value<std::string>()->default_value("default"), "gait whose standing pose to hold")
      ("duration", po::value<double>()->default_value(0.0), "simulated seconds to stand (0: until Ctrl-C)")
      ("x", po::value<double>()->default_value(-10.0), "position x, m")
      ("y", po::value<double>()->default_value(0.0), "position y, m")
      ("no-trainer", "place the robot with beam instead of the monitor port's trainer commands")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, off");
  add_session_options(opts);
  po::variables_map vm;
  if (int rc = parse_subcommand("stand", opts, args, vm); rc >= 0) return rc;
  auto log = gs::log::get("agent");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto gait = load_gait(vm["gait"].as<std::string>());
    const double duration = vm["duration"].as<double>();
    if (!(duration >= 0.0)) throw std::invalid_argument("--duration must be >= 0");
    runtime::AgentSession session(session_options(vm));
    std::optional<runtime::Trainer> trainer;
    if (monitor_port(vm)) trainer.emplace(vm["host"].as<std::string>(), monitor_port(vm), std::chrono::seconds(3));

    // place the robot, then hold the standing pose with a status line each simulated second
    runtime::TrialOptions place;
    place.start_x = vm["x"].as<double>();
    place.start_y = vm["y"].as<double>();
    double t0 = -1.0, next_status = 0.0;
    const bool standing = runtime::stand_still(session, trainer ? &*trainer : nullptr, gait, place, duration,
                                      [&](const runtime::RobotLink& a) {
      const auto& s = a.state();
      if (t0 < 0.0) t0 = next_status = s.time;
      if (s.time >= next_status - 1e-9) {
        const double force = (s.left_foot ? s.left_foot->force.z() : 0.0) + (s.right_foot ? s.right_foot->force.z() : 0.0);
        const auto h = a.estimator().torso_height();
        std::printf("t %5.1f s  torso %s m  up_z %.3f  feet %.1f N  %s\n", s.time - t0,
                    h ? std::to_string(*h).substr(0, 5).c_str() : "?", s.up_z, force,
                    a.estimator().fallen() ? "FALLEN" : "standing");
        std::fflush(stdout);
        next_status += 1.0;
      }
      return g_interrupted == 0;
    });
    if (!standing) {
      log->error("the robot fell");
      return 3;
    }
    return 0;
  } catch (const std::exception& e) {
    log->error("stand: {}", e.what());
    return 2;
  }
}

int run_trial_command(const std::vector<std::string>& args) {
  po::options_description opts(
      "usage: gaitswarm-agent trial --gait FILE|table2|constant-height|default [options]\n\n"
      "Runs walk trials on a server: place the robot, stand --settle s, walk --duration s, and score the walk\n"
      "with the fitness of Eq. 19-23 (f_dis, f_zmp, f_shake, f_falling, F). The server must send ground truth\n"
      "(gaitswarm-sim --sense-mypos). With --json the last line is one JSON object per trial (format\n"
      "gaitswarm.trial, docs/formats.md).\n\noptions");
  opts.add_options()("help,h", "show this help")
      ("gait", po::value<std::string>()->required(), "gait parameters: a preset or a JSON file (a best.json works)")
      ("trials", po::value<int>()->default_value(1), "trials in a row on one connection")
      ("json", "print each result as one JSON object (with the walk's diagnostics)")
      ("trace", po::value<std::string>(), "write the last trial's walk, cycle by cycle, as CSV to this file")
      ("publish", po::value<std::string>(),
       "append JSON lines to this file as the trials run: each trial's footstep plan on the field and the "
       "clocks every 5 walk cycles (agent/cli_publish.hpp; gaitswarm-view --gait reads them)")
      ("pace", po::value<double>()->default_value(0.0),
       "with --publish: hold the walk to this many times real time (sync mode runs as fast as the agent; 0: free)")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, off");
  add_session_options(opts);
  add_trial_options(opts);
  add_monitor_log_options(opts);
  po::variables_map vm;
  if (int rc = parse_subcommand("trial", opts, args, vm); rc >= 0) return rc;
  auto log = gs::log::get("agent");
  try {
    const auto gait = load_gait(vm["gait"].as<std::string>());
    const auto options = trial_options(vm);
    const int trials = vm["trials"].as<int>();
    if (trials < 1) throw std::invalid_argument("--trials must be at least 1");
    const auto record = recorder_options(vm);  // before connecting: a bad flag is said at once
    runtime::AgentSession session(session_options(vm));
    std::optional<runtime::Trainer> trainer;
    if (monitor_port(vm)) trainer.emplace(vm["host"].as<std::string>(), monitor_port(vm), std::chrono::seconds(3));
    // the trials walk through the recorder when --monitor-log is given
    std::optional<runtime::MonitorRecorder> recorder;
    if (record) recorder.emplace(session, *record);
    runtime::RobotLink& robot = recorder ? static_cast<runtime::RobotLink&>(*recorder) : session;
    int failed = 0;
    SessionNotes notes;
    auto run_options = options;
    run_options.keep_trace = vm.count("trace") > 0;
    // the watcher's side channel: the plan once per trial, the clocks as the walk goes
    std::optional<Publisher> publisher;
    walk::FootstepPlan plan;
    if (vm.count("publish")) {
      publisher.emplace(vm["publish"].as<std::string>(), vm["pace"].as<double>());
      run_options.on_plan = [&](const walk::FootstepPlan& p, const Eigen::Vector2d& start, double heading) {
        plan = p;
        publisher->plan(p, start, heading, session.state().server_time);
      };
      run_options.observer = [&](const runtime::RobotLink& robot, double walk_time) {
        publisher->cycle(robot.state().server_time, walk_time, plan.step_at(walk_time));
      };
    }
    for (int i = 0; i < trials; ++i) {
      if (publisher) publisher->begin_trial(i + 1);
      // trial i of a perturbed series draws from seed + i
      if (options.perturb.seed != 0) run_options.perturb.seed = options.perturb.seed + static_cast<std::uint64_t>(i);
      const runtime::TrialResult r = runtime::run_trial(robot, trainer ? &*trainer : nullptr, gait, run_options);
      notes.log(*log, session.notes());
      if (vm.count("trace") && i + 1 == trials) write_trace(vm["trace"].as<std::string>(), r.trace);
      if (!r.error.empty()) {
        log->error("trial {}: {}", i + 1, r.error);
        ++failed;
      }
      if (vm.count("json")) {
        std::cout << to_json(r).dump() << std::endl;
      } else {
        std::printf("trial %d: F %.3f  f_dis %.3f m  f_zmp %.3f  f_shake %.1f  f_falling %.1f  speed %.3f m/s  %d steps%s\n",
                    i + 1, r.terms.F, r.terms.f_dis, r.terms.f_zmp, r.terms.f_shake, r.terms.f_falling, r.speed,
                    r.steps, r.fell ? "  FELL" : "");
      }
    }
    if (recorder) log_recording(*log, *recorder, vm["monitor-log"].as<std::string>());
    return failed ? 2 : 0;
  } catch (const std::exception& e) {
    log->error("trial: {}", e.what());
    return 2;
  }
}

}  // namespace gs::agent
