#include "agent/runtime/walk_objective.hpp"
#include "common/formats.hpp"
#include "common/units.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace gs::agent::runtime {
namespace {

using nlohmann::json;
using units::deg;

double number(const json& j, const char* key, double fallback) {
  if (!j.contains(key) || j[key].is_null()) return fallback;
  if (!j[key].is_number())
    throw std::invalid_argument(std::string("objective_config.trial.") + key + " is not a number: " + j[key].dump());
  return j[key].get<double>();
}

// Throws naming the first key of `obj` that is not in `known` ("<where>.<key> is not a known <what>").
void reject_unknown(const json& obj, std::initializer_list<std::string_view> known, const std::string& where,
                    const char* what) {
  for (const auto& [key, value] : obj.items())
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw std::invalid_argument(where + "." + key + " is not a known " + what);
}

walk::GaitParams base_gait(const json& g) {
  if (g.is_null()) return walk::gait_preset("default");
  if (g.is_string()) {
    const std::string name = g.get<std::string>();
    for (const auto& preset : walk::gait_preset_names())
      if (name == preset) return walk::gait_preset(name);
    // a file (a previous run's best.json holds its gait under "gait")
    std::ifstream in(name);
    if (!in) throw std::invalid_argument("objective_config.gait '" + name + "' is neither a preset nor a readable file");
    json j;
    try {
      in >> j;
    } catch (const json::exception& e) {
      throw std::invalid_argument("objective_config.gait '" + name + "' is not JSON: " + e.what());
    }
    // a best.json (any version it converts; a newer one refused)
    if (j.is_object() && (j.contains("format") || (j.contains("gait") && j.contains("position")))) {
      try {
        j = formats::upgrade(std::move(j), formats::Kind::best, name);
      } catch (const formats::FormatError& e) {
        throw std::invalid_argument(std::string("objective_config.gait ") + e.what());
      }
    }
    return base_gait(j.is_object() && j.contains("gait") ? j["gait"] : j);
  }
  if (g.is_object()) return walk::gait_from_json(g.contains("gait") && g["gait"].is_object() ? g["gait"] : g);
  throw std::invalid_argument("objective_config.gait must be a preset name, a file or an object, not " + g.dump());
}

}  // namespace

WalkObjectiveConfig walk_objective_config(const std::vector<std::string>& names, const json& objective_config) {
  if (!objective_config.is_null() && !objective_config.is_object())
    throw std::invalid_argument("objective_config must be an object, not " + objective_config.dump());
  const json none = json::object();
  const json& oc = objective_config.is_object() ? objective_config : none;

  WalkObjectiveConfig c;
  for (const auto& n : names) (void)walk::GaitParams::info(n);  // throws naming an unknown parameter
  c.names = names;
  c.base = base_gait(oc.contains("gait") ? oc["gait"] : json());

  const json& t = oc.contains("trial") ? oc["trial"] : none;
  if (!t.is_object()) throw std::invalid_argument("objective_config.trial must be an object");
  reject_unknown(t,
                 {"duration", "settle", "x", "y", "heading_deg", "forward", "lateral", "turn_deg", "gamma1", "gamma2",
                  "gamma3", "shake_threshold", "shake_penalty", "fall_penalty", "infeasible_penalty",
                  "overspeed_penalty", "overspeed_limit", "limit_penalty", "zmp_miss_penalty", "zmp_miss_allowed", "kp", "start_hold", "start_shift", "ramp_steps", "repeats",
                  "perturb", "targets", "target_time", "steer", "stop_radius", "placement", "hold_line", "start"},
                 "objective_config.trial", "trial key");
  TrialOptions& o = c.trial;
  o.duration = number(t, "duration", o.duration);
  o.settle = number(t, "settle", o.settle);
  if (t.contains("start")) {
    // how the robot is put at its start: "reset" (standing still, where the server offers it:
    // gaitswarm-sim) or "move" (set down while it moves, as every real rcssserver3d does)
    const json& st = t["start"];
    if (!st.is_string() || (st != "reset" && st != "move"))
      throw std::invalid_argument("objective_config.trial.start must be \"reset\" or \"move\", not " + st.dump());
    o.move_start = st == "move";
  }
  o.start_x = number(t, "x", o.start_x);
  o.start_y = number(t, "y", o.start_y);
  o.start_heading = number(t, "heading_deg", 0.0) * deg;
  if (t.contains("forward")) o.request.forward = number(t, "forward", 0.0);
  o.request.lateral = number(t, "lateral", 0.0);
  o.request.turn = number(t, "turn_deg", 0.0) * deg;
  o.fitness.gamma1 = number(t, "gamma1", o.fitness.gamma1);
  o.fitness.gamma2 = number(t, "gamma2", o.fitness.gamma2);
  o.fitness.gamma3 = number(t, "gamma3", o.fitness.gamma3);
  o.fitness.shake_threshold = number(t, "shake_threshold", o.fitness.shake_threshold);
  o.fitness.shake_penalty = number(t, "shake_penalty", o.fitness.shake_penalty);
  o.fitness.fall_penalty = number(t, "fall_penalty", o.fitness.fall_penalty);
  o.fitness.infeasible_penalty = number(t, "infeasible_penalty", o.fitness.infeasible_penalty);
  o.fitness.overspeed_penalty = number(t, "overspeed_penalty", o.fitness.overspeed_penalty);
  o.fitness.overspeed_limit = number(t, "overspeed_limit", o.fitness.overspeed_limit);
  o.fitness.limit_penalty = number(t, "limit_penalty", o.fitness.limit_penalty);
  o.fitness.zmp_miss_penalty = number(t, "zmp_miss_penalty", o.fitness.zmp_miss_penalty);
  o.fitness.zmp_miss_allowed = number(t, "zmp_miss_allowed", o.fitness.zmp_miss_allowed);
  // these replace the gait's own values when given
  auto optional = [&](const char* key) -> std::optional<double> {
    if (!t.contains(key) || t[key].is_null()) return std::nullopt;
    return number(t, key, 0.0);
  };
  o.kp = optional("kp");
  o.start_hold = optional("start_hold");
  o.start_shift = optional("start_shift");
  o.ramp_steps = optional("ramp_steps");
  if (t.contains("hold_line") && !t["hold_line"].is_null() && t["hold_line"] != false) {
    // true, or {"lookahead": m, "turn_gain": g}: the straight trial holds its start line (LineHold)
    const json& h = t["hold_line"];
    if (!h.is_boolean() && !h.is_object())
      throw std::invalid_argument("objective_config.trial.hold_line must be true, false or {\"lookahead\", \"turn_gain\"}, not " + h.dump());
    LineHold hold;
    if (h.is_object()) {
      reject_unknown(h, {"lookahead", "turn_gain"}, "objective_config.trial.hold_line", "key");
      hold.lookahead = number(h, "lookahead", hold.lookahead);
      hold.turn_gain = number(h, "turn_gain", hold.turn_gain);
    }
    if (t.contains("targets")) throw std::invalid_argument("objective_config.trial.hold_line is a straight trial's: walks to targets steer themselves");
    o.hold_line = hold;
  }
  const double repeats = number(t, "repeats", 1.0);
  if (!(repeats >= 1.0 && repeats <= 20.0 && repeats == std::floor(repeats)))
    throw std::invalid_argument("objective_config.trial.repeats = " + t["repeats"].dump() + " must be a whole number in 1..20");
  c.repeats = static_cast<int>(repeats);
  if (t.contains("perturb")) {
    const json& p = t["perturb"];
    if (!p.is_object()) throw std::invalid_argument("objective_config.trial.perturb must be an object");
    reject_unknown(p, {"seed", "heading_deg", "delay", "jolt", "jolt_length", "gyro_jitter_deg", "clock_step"},
                   "objective_config.trial.perturb", "perturbation key");
    const double seed = number(p, "seed", 0.0);
    if (!(seed >= 0.0 && seed < 1e15 && seed == std::floor(seed)))
      throw std::invalid_argument("objective_config.trial.perturb.seed must be a whole number >= 0");
    o.perturb.seed = static_cast<std::uint64_t>(seed);
    o.perturb.heading = number(p, "heading_deg", 0.0) * deg;
    o.perturb.delay = number(p, "delay", 0.0);
    o.perturb.jolt = number(p, "jolt", 0.0);
    o.perturb.jolt_length = number(p, "jolt_length", o.perturb.jolt_length);
    o.perturb.gyro_jitter = number(p, "gyro_jitter_deg", 0.0) * deg;
    o.perturb.clock_step = number(p, "clock_step", 0.0);
  }
  if (t.contains("targets")) {
    const json& list = t["targets"];
    if (!list.is_array() || list.empty())
      throw std::invalid_argument("objective_config.trial.targets must be a non-empty list of {\"distance\", \"bearing_deg\"}");
    // a point {"distance", "bearing_deg"} from the start pose (a target may add "via")
    auto read_point = [&](const json& e, const std::string& key, std::initializer_list<std::string_view> keys) {
      if (!e.is_object()) throw std::invalid_argument(key + " must be an object");
      reject_unknown(e, keys, key, "key");
      const std::pair<double, double> point{number(e, "distance", -1.0), number(e, "bearing_deg", 0.0) * deg};
      if (!(point.first > 0.0 && point.first <= 30.0)) throw std::invalid_argument(key + ".distance must be in (0, 30] m");
      return point;
    };
    for (std::size_t i = 0; i < list.size(); ++i) {
      const json& e = list[i];
      const std::string key = "objective_config.trial.targets[" + std::to_string(i) + "]";
      const auto [distance, bearing] = read_point(e, key, {"distance", "bearing_deg", "via"});
      TargetPoint p{distance, bearing, {}};
      if (e.contains("via")) {
        const json& via = e["via"];
        if (!via.is_array()) throw std::invalid_argument(key + ".via must be a list of {\"distance\", \"bearing_deg\"}");
        for (std::size_t k = 0; k < via.size(); ++k)
          p.via.push_back(read_point(via[k], key + ".via[" + std::to_string(k) + "]", {"distance", "bearing_deg"}));
      }
      c.targets.push_back(p);
    }
    // every target is walked `repeats` times, walk r of target i with perturbation seed
    // seed + r * targets + i: goto takes a trial's start disturbances, not its jolt or clock step
    if (o.perturb.jolt > 0.0 || o.perturb.clock_step > 0.0)
      throw std::invalid_argument("objective_config.trial.targets: perturb.jolt and perturb.clock_step are a straight trial's "
                                  "only (a walk to targets takes seed, heading_deg, delay, gyro_jitter_deg)");
  }
  if (t.contains("stop_radius") && !t["stop_radius"].is_null()) {
    if (!t.contains("targets")) throw std::invalid_argument("objective_config.trial.stop_radius needs targets");
    c.stop_radius = number(t, "stop_radius", 0.0);
    if (!(*c.stop_radius >= 0.02 && *c.stop_radius <= 5.0))
      throw std::invalid_argument("objective_config.trial.stop_radius must be in [0.02, 5] m");
  }
  if (t.contains("placement")) {
    const json& pl = t["placement"];
    if (!t.contains("targets")) throw std::invalid_argument("objective_config.trial.placement needs targets");
    if (!pl.is_object()) throw std::invalid_argument("objective_config.trial.placement must be an object {seed, distance, bearing_deg}");
    reject_unknown(pl, {"seed", "distance", "bearing_deg"}, "objective_config.trial.placement", "placement key");
    const double seed = number(pl, "seed", 1.0);
    if (!(seed >= 0.0 && seed == std::floor(seed) && seed < 9.0e15))
      throw std::invalid_argument("objective_config.trial.placement.seed must be a whole number >= 0");
    c.placement.seed = static_cast<std::uint64_t>(seed);
    c.placement.distance = number(pl, "distance", 0.0);
    c.placement.bearing = number(pl, "bearing_deg", 0.0) * deg;
    if (!(c.placement.distance >= 0.0 && c.placement.distance <= 5.0))
      throw std::invalid_argument("objective_config.trial.placement.distance must be in [0, 5] m");
    if (!(c.placement.bearing >= 0.0 && c.placement.bearing <= 90.0 * deg))
      throw std::invalid_argument("objective_config.trial.placement.bearing_deg must be in [0, 90] deg");
    for (std::size_t i = 0; i < c.targets.size(); ++i)
      if (c.placement.distance >= c.targets[i].distance)
        throw std::invalid_argument("objective_config.trial.placement.distance must be below every target's distance (targets[" +
                                    std::to_string(i) + "] is " + std::to_string(c.targets[i].distance) + " m)");
  }
  c.target_time = number(t, "target_time", c.target_time);
  if (!(c.target_time > 0.0 && c.target_time <= 600.0))
    throw std::invalid_argument("objective_config.trial.target_time must be in (0, 600] s");
  if (t.contains("steer")) {
    const json& st = t["steer"];
    if (!st.is_object()) throw std::invalid_argument("objective_config.trial.steer must be an object");
    reject_unknown(st, {"turn_gain", "lateral_range", "arrive_radius", "min_forward", "slow_time", "slow_min"},
                   "objective_config.trial.steer", "steering key");
    c.steer.turn_gain = number(st, "turn_gain", c.steer.turn_gain);
    c.steer.lateral_range = number(st, "lateral_range", c.steer.lateral_range);
    c.steer.arrive_radius = number(st, "arrive_radius", c.steer.arrive_radius);
    c.steer.min_forward = number(st, "min_forward", c.steer.min_forward);
    c.steer.slow_time = number(st, "slow_time", c.steer.slow_time);
    c.steer.slow_min = number(st, "slow_min", c.steer.slow_min);
    c.steer.validate();
  }
  o.validate();
  return c;
}

TargetPoint placed_target(const TargetPoint& p, const TargetPlacement& placement, std::uint64_t walk_index) {
  if (!placement.active()) return p;
  std::mt19937_64 rng(placement.seed + walk_index);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double turn = placement.bearing * u(rng);
  const double scale = 1.0 + placement.distance * u(rng) / p.distance;
  TargetPoint q{p.distance * scale, p.bearing + turn, {}};
  for (const auto& [distance, bearing] : p.via) q.via.emplace_back(distance * scale, bearing + turn);
  return q;
}

WalkObjective::WalkObjective(const SessionOptions& session, unsigned short monitor_port, WalkObjectiveConfig config)
    : config_(std::move(config)), session_(std::make_unique<AgentSession>(session)) {
  if (monitor_port != 0) trainer_ = std::make_unique<Trainer>(session.host, monitor_port, session.connect_timeout);
  unum_ = session_->state().unum;
  side_ = session_->state().side;
  start_idling();
}

WalkObjective::~WalkObjective() {
  try {
    stop_idling();
  } catch (...) {
    // the server is gone: nothing to tell it
  }
}

void WalkObjective::start_idling() {
  idle_ = true;
  idler_ = std::thread([this] {
    // every motor still, one reply per perception, until the next evaluation
    std::vector<proto::HingeCommand> still;
    for (const auto& j : session_->robot_type().joints) still.push_back({j.effector, 0.0});
    try {
      while (idle_) {
        session_->step(still);
        if (trainer_) trainer_->drain();
      }
    } catch (...) {
      idle_error_ = std::current_exception();
    }
  });
}

void WalkObjective::stop_idling() {
  idle_ = false;
  if (idler_.joinable()) idler_.join();
  if (idle_error_) std::rethrow_exception(std::exchange(idle_error_, nullptr));
}

walk::GaitParams WalkObjective::gait_at(std::span<const double> position) const {
  if (position.size() != config_.names.size())
    throw std::invalid_argument("walk objective: " + std::to_string(position.size()) + " coordinates for " +
                                std::to_string(config_.names.size()) + " parameters");
  walk::GaitParams g = config_.base;
  for (std::size_t i = 0; i < position.size(); ++i) g.set(config_.names[i], position[i]);
  return g;
}

TrialResult WalkObjective::walk_to_targets(const walk::GaitParams& gait) {
  const TrialOptions& t = config_.trial;
  TrialResult total;
  double score_sum = 0.0;
  const std::size_t n = config_.targets.size() * static_cast<std::size_t>(config_.repeats);
  auto at = [&](double distance, double bearing) {
    return Eigen::Vector2d(t.start_x + distance * std::cos(t.start_heading + bearing),
                           t.start_y + distance * std::sin(t.start_heading + bearing));
  };
  for (std::size_t w_index = 0; w_index < n; ++w_index) {
    const TargetPoint p = placed_target(config_.targets[w_index % config_.targets.size()], config_.placement, w_index);
    GotoOptions g;
    static_cast<WalkSetup&>(g) = t;  // the trial's start, settle, joint control and walk timing
    g.max_time = config_.target_time;
    g.target = at(p.distance, p.bearing);
    for (const auto& [distance, bearing] : p.via) g.via.push_back(at(distance, bearing));
    g.steer = config_.steer;
    g.stop_radius = config_.stop_radius;
    g.perturb = t.perturb;
    if (g.perturb.seed != 0) g.perturb.seed += w_index;
    const GotoResult r = walk_to(*session_, trainer_.get(), gait, g);
    if (!r.error.empty() && !r.fell) {
      // a gait the engine rejects fails every walk alike
      total.error = r.error;
      total.fell = true;
      total.terms.f_falling = t.fitness.fall_penalty;
      total.terms.F = -t.fitness.fall_penalty;
      scores_.assign(n, total.terms.F);
      return total;
    }
    // the course's length over the time taken; with stop_radius the time to stand on the point
    TargetWalk w;
    w.start_distance = r.course_length;
    w.end_distance = (r.end - g.target).norm();
    w.reached = r.reached && (!config_.stop_radius || r.stopped);
    w.time = config_.stop_radius ? r.walked : r.time;
    w.fell = r.fell;
    const double score = target_score(w, config_.target_time, t.fitness.fall_penalty);
    scores_.push_back(score);
    score_sum += score;
    total.walked += r.walked;
    total.steps += r.steps;
    total.fell = total.fell || r.fell;
    total.terms.f_dis += w.start_distance - w.end_distance;
    if (r.fell) total.terms.f_falling += t.fitness.fall_penalty / static_cast<double>(n);
  }
  total.terms.F = score_sum / static_cast<double>(n);
  total.speed = total.walked > 0.0 ? total.terms.f_dis / total.walked : 0.0;
  return total;
}

double WalkObjective::operator()(std::span<const double> position) {
  stop_idling();
  const walk::GaitParams gait = gait_at(position);
  scores_.clear();
  measures_.clear();
  double F = 0.0;
  if (config_.targets.empty()) {
    F = run_trials(gait);
  } else {
    last_ = walk_to_targets(gait);
    F = last_.terms.F;
    measures_ = {{"speed", last_.speed}, {"falls", last_.fell ? 1.0 : 0.0}};
  }
  // a sync-mode server names the robot a cycle or two after the init
  if (!unum_) unum_ = session_->state().unum;
  if (!side_) side_ = session_->state().side;
  notes_ = session_->notes();  // before the idle thread steps the session again
  start_idling();
  return -F;
}

double WalkObjective::run_trials(const walk::GaitParams& gait) {
  double sum = 0.0, speed = 0.0, falls = 0.0;
  for (int r = 0; r < config_.repeats; ++r) {
    // trial r of every evaluation draws the same perturbation
    TrialOptions options = config_.trial;
    if (options.perturb.seed != 0) options.perturb.seed += static_cast<std::uint64_t>(r);
    last_ = run_trial(*session_, trainer_.get(), gait, options);
    scores_.push_back(last_.terms.F);
    sum += last_.terms.F;
    // a gait the engine rejects fails every trial alike (and walks none: no measures)
    if (!last_.error.empty()) return last_.terms.F;
    speed += last_.speed;
    falls += last_.fell ? 1.0 : 0.0;
  }
  measures_ = {{"speed", speed / config_.repeats}, {"falls", falls}};
  return sum / config_.repeats;
}

}  // namespace gs::agent::runtime
