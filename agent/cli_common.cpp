#include "agent/cli_common.hpp"
#include "proto/monitor_log.hpp"

#include <cctype>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <cmath>
#include <numbers>

#include "common/formats.hpp"
#include "common/log.hpp"
#include "common/units.hpp"

namespace gs::agent {

namespace po = boost::program_options;

walk::GaitParams load_gait(const std::string& what) {
  for (const auto& name : walk::gait_preset_names())
    if (what == name) return walk::gait_preset(name);
  std::ifstream in(what);
  if (!in)
    throw std::invalid_argument("--gait '" + what +
                                "' is neither a preset (default, table2, constant-height) nor a readable file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("--gait '" + what + "' is not valid JSON: " + e.what());
  }
  // a best.json of the optimizer (any version it converts; a newer one refused) holds the gait under "gait"
  if (j.is_object() && (j.contains("format") || (j.contains("gait") && j.contains("position")))) {
    try {
      j = formats::upgrade(std::move(j), formats::Kind::best, what);
    } catch (const formats::FormatError& e) {
      throw std::invalid_argument(std::string("--gait ") + e.what());
    }
  }
  try {
    if (j.is_object() && j.contains("gait") && j["gait"].is_object()) return walk::gait_from_json(j["gait"]);
    return walk::gait_from_json(j);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--gait '" + what + "': " + e.what());
  }
}

void add_session_options(po::options_description& opts) {
  opts.add_options()
      ("host", po::value<std::string>()->default_value("127.0.0.1"), "server address")
      ("port", po::value<unsigned short>()->default_value(3100), "server agent port")
      ("monitor-port", po::value<unsigned short>()->default_value(3200), "server monitor (trainer) port")
      ("team", po::value<std::string>()->default_value("gaitswarm"), "team name")
      ("unum", po::value<int>()->default_value(0), "uniform number (0: the next free one)")
      ("type", po::value<int>()->default_value(0), "robot type 0..4")
      ("async", "real-time server: do not end cycles with (syn)")
      ("timeout-ms", po::value<int>()->default_value(3000), "longest wait for a perception before giving up");
}

runtime::SessionOptions session_options(const po::variables_map& vm) {
  runtime::SessionOptions o;
  o.host = vm["host"].as<std::string>();
  o.port = vm["port"].as<unsigned short>();
  o.team = vm["team"].as<std::string>();
  o.unum = vm["unum"].as<int>();
  o.robot_type = vm["type"].as<int>();
  o.sync = vm.count("async") == 0;
  const int timeout = vm["timeout-ms"].as<int>();
  if (timeout < 100 || timeout > 600000)
    throw std::invalid_argument("--timeout-ms " + std::to_string(timeout) + " must be in 100..600000");
  o.cycle_timeout = std::chrono::milliseconds(timeout);
  o.connect_timeout = std::chrono::milliseconds(timeout);
  o.first_perception_timeout = std::chrono::milliseconds(std::max(timeout, 10000));
  o.validate();
  return o;
}

unsigned short monitor_port(const po::variables_map& vm) {
  return vm.count("no-trainer") ? 0 : vm["monitor-port"].as<unsigned short>();
}

void add_monitor_log_options(po::options_description& opts) {
  opts.add_options()
      ("monitor-log", po::value<std::string>(),
       "record the server's monitor stream (its --monitor-port) to this file as rcssserver3d's sparkmonitor.log: "
       "watch it again with gaitswarm-view --log FILE (or RoboViz)")
      ("monitor-log-step", po::value<double>()->default_value(proto::kMonitorLogStep, "0.2"),
       "simulated seconds between two --monitor-log lines, a multiple of the 0.02 s cycle (rcssserver3d's "
       "$monitorLoggerStep)");
}

std::optional<runtime::RecorderOptions> recorder_options(const po::variables_map& vm) {
  if (!vm.count("monitor-log")) return std::nullopt;
  runtime::RecorderOptions o;
  o.host = vm["host"].as<std::string>();
  o.monitor_port = vm["monitor-port"].as<unsigned short>();
  o.path = vm["monitor-log"].as<std::string>();
  o.interval_cycles = proto::monitor_log_cycles(vm["monitor-log-step"].as<double>());
  o.connect_timeout = std::chrono::milliseconds(vm["timeout-ms"].as<int>());
  o.validate();
  return o;
}

void log_recording(spdlog::logger& log, const runtime::MonitorRecorder& recorder, const std::string& path) {
  log.info("monitor log {}: {} lines (gaitswarm-view --log {})", path, recorder.lines(), path);
  if (recorder.skipped() > 0)
    log.warn("monitor log {}: skipped {} monitor messages; the first: {}", path, recorder.skipped(),
             recorder.first_error());
}

void add_trial_options(po::options_description& opts) {
  const runtime::TrialOptions d;
  const runtime::FitnessOptions f;
  opts.add_options()
      ("duration", po::value<double>()->default_value(d.duration), "walking time of a trial, s")
      ("settle", po::value<double>()->default_value(d.settle), "standing still at the start before walking, s")
      ("x", po::value<double>()->default_value(d.start_x), "start position x on the field, m")
      ("y", po::value<double>()->default_value(d.start_y), "start position y on the field, m")
      ("heading", po::value<double>()->default_value(0.0), "start heading, degrees (0 faces +x)")
      ("forward", po::value<double>(), "forward motion per step, m (default: the gait's Ds)")
      ("lateral", po::value<double>()->default_value(0.0), "sideways motion per step, m, + to the left")
      ("turn", po::value<double>()->default_value(0.0), "turn per step, degrees, + counter-clockwise")
      ("hold-line",
       "steer the walk to hold its start line (through the settled start along --heading): at every step goto's "
       "controller turns toward the point --line-lookahead ahead on the line (a forward walk only; needs myorien). "
       "Without it the trial walks its fixed request, as the paper's")
      ("line-lookahead", po::value<double>()->default_value(runtime::LineHold{}.lookahead),
       "with --hold-line: how far ahead on the line the walk aims, m")
      ("line-gain", po::value<double>()->default_value(runtime::LineHold{}.turn_gain),
       "with --hold-line: the fraction of the bearing error turned per step")
      ("gamma1", po::value<double>()->default_value(f.gamma1), "Eq. 23 weight of f_dis")
      ("gamma2", po::value<double>()->default_value(f.gamma2), "Eq. 23 weight of f_zmp")
      ("gamma3", po::value<double>()->default_value(f.gamma3), "Eq. 23 weight of f_shake")
      ("shake-threshold", po::value<double>()->default_value(f.shake_threshold), "Eq. 22 threshold th, m")
      ("shake-penalty", po::value<double>()->default_value(f.shake_penalty), "Eq. 22 penalty c per shaky double support")
      ("fall-penalty", po::value<double>()->default_value(f.fall_penalty), "Eq. 23 f_falling when the robot falls")
      ("infeasible-penalty", po::value<double>()->default_value(f.infeasible_penalty),
       "subtracted from F when the vertical CoM plan is infeasible (g + cdd_z <= 0)")
      ("overspeed-penalty", po::value<double>()->default_value(f.overspeed_penalty),
       "subtracted from F per unit of planned peak joint rate / max speed above --overspeed-limit")
      ("overspeed-limit", po::value<double>()->default_value(f.overspeed_limit), "planned peak joint rate / max speed allowed")
      ("limit-penalty", po::value<double>()->default_value(f.limit_penalty),
       "subtracted from F per unit of the fraction of walk cycles whose planned leg targets are out of reach or limits")
      ("zmp-miss-penalty", po::value<double>()->default_value(f.zmp_miss_penalty),
       "subtracted from F per m by which the plan's CoM misses its ZMP reference (at worst) beyond --zmp-miss-allowed")
      ("zmp-miss-allowed", po::value<double>()->default_value(f.zmp_miss_allowed), "planned ZMP miss allowed, m")
      ("kp", po::value<double>(), "joint controller gain, 1/s (default: the gait's kp)")
      ("start-hold", po::value<double>(),
       "the walk stands this long before its ZMP starts to move, s, within --duration (default: the gait's)")
      ("start-shift", po::value<double>(), "the ZMP's shift onto the first support foot, s (default: the gait's)")
      ("ramp-steps", po::value<double>(), "the first N steps grow linearly to the full step (default: the gait's)")
      ("perturb-seed", po::value<std::uint64_t>()->default_value(0),
       "seed of the trial's perturbations (0: none; trial i of --trials uses seed + i)")
      ("perturb-heading", po::value<double>()->default_value(3.0), "perturbed start heading: uniform in +-this, degrees")
      ("perturb-delay", po::value<double>()->default_value(0.5), "perturbed start: extra standing uniform in [0, this], s")
      ("perturb-jolt", po::value<double>()->default_value(0.0), "a seeded hip pulse of this amplitude during the walk, rad")
      ("perturb-gyro-jitter", po::value<double>()->default_value(0.0),
       "seeded noise on the GYR read each walk cycle, uniform in +-this, deg/s (0.01: the perceptor's last digit)")
      ("perturb-clock-step", po::value<double>()->default_value(0.0),
       "one seeded jump of the walk's clock by +-this at a drawn time, s (0.01: an odd step of rcssserver3d's clock)")
      ("nudge", po::value<std::string>(),
       "one small difference in one cycle, to see whether the walk forgets it: command:REL@T (every hinge velocity "
       "of the cycle at walk time T s times 1 + REL), gyro:RATE@T (rad/s, or e.g. 0.01deg for deg/s, added to the "
       "roll and pitch rates of the next GYR) or clock:S@T (the walk's clock S s ahead from T on); "
       "scripts/experiments/walk-divergence.py compares the traces")
      ("no-trainer", "place the robot with beam instead of the monitor port's trainer commands")
      ("move-start",
       "start as a real rcssserver3d starts a fresh robot: after gaitswarm-sim's reset the joints blend to the "
       "stand and the trainer's move sets the robot down just above its standing height while they still move "
       "(without it the reset puts it down standing still; a real server has no reset and always moves it)");
}

runtime::TrialOptions trial_options(const po::variables_map& vm) {
  using units::deg;
  runtime::TrialOptions o;
  if (vm.count("nudge")) o.nudge = runtime::Nudge::parse(vm["nudge"].as<std::string>());
  o.duration = vm["duration"].as<double>();
  o.settle = vm["settle"].as<double>();
  o.move_start = vm.count("move-start") > 0;
  o.start_x = vm["x"].as<double>();
  o.start_y = vm["y"].as<double>();
  o.start_heading = vm["heading"].as<double>() * deg;
  if (vm.count("forward")) o.request.forward = vm["forward"].as<double>();
  o.request.lateral = vm["lateral"].as<double>();
  o.request.turn = vm["turn"].as<double>() * deg;
  if (vm.count("hold-line"))
    o.hold_line = runtime::LineHold{vm["line-lookahead"].as<double>(), vm["line-gain"].as<double>()};
  o.fitness.gamma1 = vm["gamma1"].as<double>();
  o.fitness.gamma2 = vm["gamma2"].as<double>();
  o.fitness.gamma3 = vm["gamma3"].as<double>();
  o.fitness.shake_threshold = vm["shake-threshold"].as<double>();
  o.fitness.shake_penalty = vm["shake-penalty"].as<double>();
  o.fitness.fall_penalty = vm["fall-penalty"].as<double>();
  o.fitness.infeasible_penalty = vm["infeasible-penalty"].as<double>();
  o.fitness.overspeed_penalty = vm["overspeed-penalty"].as<double>();
  o.fitness.overspeed_limit = vm["overspeed-limit"].as<double>();
  o.fitness.limit_penalty = vm["limit-penalty"].as<double>();
  o.fitness.zmp_miss_penalty = vm["zmp-miss-penalty"].as<double>();
  o.fitness.zmp_miss_allowed = vm["zmp-miss-allowed"].as<double>();
  auto optional = [&](const char* key) -> std::optional<double> {
    if (!vm.count(key)) return std::nullopt;
    return vm[key].as<double>();
  };
  o.kp = optional("kp");
  o.start_hold = optional("start-hold");
  o.start_shift = optional("start-shift");
  o.ramp_steps = optional("ramp-steps");
  o.perturb.seed = vm["perturb-seed"].as<std::uint64_t>();
  o.perturb.heading = vm["perturb-heading"].as<double>() * deg;
  o.perturb.delay = vm["perturb-delay"].as<double>();
  o.perturb.jolt = vm["perturb-jolt"].as<double>();
  o.perturb.gyro_jitter = vm["perturb-gyro-jitter"].as<double>() * deg;
  o.perturb.clock_step = vm["perturb-clock-step"].as<double>();
  o.validate();
  return o;
}

std::vector<std::string> spell_negative_values(const po::options_description& opts, const std::vector<std::string>& args) {
  // a negative number: '-', then a digit or '.' and a digit (no option of ours is spelt so)
  auto negative = [](const std::string& t) {
    return t.size() > 1 && t[0] == '-' &&
           (std::isdigit(static_cast<unsigned char>(t[1])) ||
            (t[1] == '.' && t.size() > 2 && std::isdigit(static_cast<unsigned char>(t[2]))));
  };
  auto composing_multitoken = [&](const std::string& t) {
    if (t.rfind("--", 0) != 0 || t.size() <= 2 || t.find('=') != std::string::npos) return false;
    const auto* d = opts.find_nothrow(t.substr(2), false);
    return d && d->semantic()->max_tokens() > 1 && d->semantic()->is_composing();
  };
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size();) {
    if (!composing_multitoken(args[i])) {
      out.push_back(args[i++]);
      continue;
    }
    // the option's values: the tokens up to the next one that is an option and not a number
    const std::string& option = args[i];
    std::size_t end = i + 1;
    bool any_negative = false;
    while (end < args.size() && (args[end].rfind('-', 0) != 0 || negative(args[end]))) {
      any_negative = any_negative || negative(args[end]);
      ++end;
    }
    if (!any_negative || end == i + 1) {
      out.insert(out.end(), args.begin() + static_cast<std::ptrdiff_t>(i), args.begin() + static_cast<std::ptrdiff_t>(end));
    } else {
      for (std::size_t k = i + 1; k < end; ++k) out.push_back(option + "=" + args[k]);  // one occurrence per value
    }
    i = end;
  }
  return out;
}

int parse_subcommand(const char* name, const po::options_description& opts, const std::vector<std::string>& args,
                     po::variables_map& vm) {
  try {
    po::store(po::command_line_parser(spell_negative_values(opts, args)).options(opts).run(), vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    po::notify(vm);
    gs::log::set_level(vm["log-level"].as<std::string>());
  } catch (const std::exception& e) {
    std::cerr << "gaitswarm-agent " << name << ": " << e.what() << "\n(see gaitswarm-agent " << name << " --help)\n";
    return 1;
  }
  return -1;
}

void SessionNotes::log(spdlog::logger& log, const runtime::ServerNotes& n) {
  if (!said_skipped_ && n.skipped_items > 0) {
    log.warn("the server sent an unusable value ({}); its item was skipped and the rest of the perception kept "
             "({} such items so far; said once per session)",
             n.first_skipped, n.skipped_items);
    said_skipped_ = true;
  }
  if (!said_clock_ && n.clock_irregular > 0) {
    log.info("the server's clock stepped off the 20 ms grid ({} times so far, now {:.2f} s: rcssserver3d keeps it in a "
             "float); the agent counts cycles and is not affected (said once per session)",
             n.clock_irregular, n.server_time);
    said_clock_ = true;
  }
}

}  // namespace gs::agent
