#include "proto/cluster_messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace gs::proto {

using nlohmann::json;

namespace {

// ---- readers --------------------------------------------------------------------------------

// Propagates an error out of a function returning a Result or an std::optional<Error>.
#define GS_TRY(target, expr)          \
  do {                                \
    auto gs_r_ = (expr);              \
    if (!gs_r_) return gs_r_.error(); \
    target = std::move(gs_r_).value(); \
  } while (false)

Error field_error(std::string_view field, std::string reason) { return Error{0, std::string(field), std::move(reason)}; }

std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string join(std::string_view type, std::string_view key) { return std::string(type) + "." + std::string(key); }

Result<const json*> member(const json& obj, std::string_view type, std::string_view key) {
  auto it = obj.find(key);
  if (it == obj.end()) return field_error(join(type, key), "missing");
  return &*it;
}

Result<long long> get_int(const json& obj, std::string_view type, std::string_view key) {
  const json* v = nullptr;
  GS_TRY(v, member(obj, type, key));
  if (v->is_number_integer()) return v->get<long long>();
  return field_error(join(type, key), "expected an integer, got " + shown(*v));
}

Result<int> get_int32(const json& obj, std::string_view type, std::string_view key) {
  long long v = 0;
  GS_TRY(v, get_int(obj, type, key));
  if (v < INT32_MIN || v > INT32_MAX) return field_error(join(type, key), "integer " + std::to_string(v) + " out of range");
  return static_cast<int>(v);
}

Result<double> number_of(const json& v, const std::string& field) {
  if (v.is_number()) return v.get<double>();
  return field_error(field, "expected a finite number, got " + shown(v));
}

Result<double> get_double(const json& obj, std::string_view type, std::string_view key) {
  const json* v = nullptr;
  GS_TRY(v, member(obj, type, key));
  return number_of(*v, join(type, key));
}

// a fitness: a number, or null for +inf ("not evaluated yet")
Result<double> get_fitness(const json& obj, std::string_view type, std::string_view key) {
  const json* v = nullptr;
  GS_TRY(v, member(obj, type, key));
  if (v->is_null()) return std::numeric_limits<double>::infinity();
  return number_of(*v, join(type, key));
}

json fitness_json(double f) { return std::isinf(f) && f > 0 ? json(nullptr) : json(f); }

Result<bool> get_bool(const json& obj, std::string_view type, std::string_view key) {
  const json* v = nullptr;
  GS_TRY(v, member(obj, type, key));
  if (v->is_boolean()) return v->get<bool>();
  return field_error(join(type, key), "expected true or false, got " + shown(*v));
}

Result<std::string> get_string(const json& obj, std::string_view type, std::string_view key) {
  const json* v = nullptr;
  GS_TRY(v, member(obj, type, key));
  if (v->is_string()) return v->get<std::string>();
  return field_error(join(type, key), "expected a string, got " + shown(*v));
}

Result<std::vector<double>> doubles_of(const json& v, const std::string& field) {
  if (!v.is_array()) return field_error(field, "expected an array of numbers, got " + shown(v));
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    double x = 0.0;
    GS_TRY(x, number_of(v[i], field + "[" + std::to_string(i) + "]"));
    out.push_back(x);
  }
  return out;
}

Result<std::vector<double>> get_doubles(const json& obj, std::string_view type, std::string_view key) {
  const json* v = nullptr;
  GS_TRY(v, member(obj, type, key));
  return doubles_of(*v, join(type, key));
}

// ---- bodies -------------------------------------------------------------------------------

Result<ClusterBody> read_hello(const json& j) {
  Hello h;
  std::string role;
  GS_TRY(role, get_string(j, "hello", "role"));
  if (role == "master") {
    h.role = Role::master;
  } else if (role == "swap") {
    h.role = Role::swap;
  } else if (role == "client") {
    h.role = Role::client;
  } else {
    return field_error("hello.role", "expected master, swap or client, got \"" + role + "\"");
  }
  GS_TRY(h.swarm_id, get_int32(j, "hello", "swarm"));
  GS_TRY(h.client_id, get_int32(j, "hello", "client"));
  return ClusterBody{h};
}

Result<Params> read_params_object(const json& j) {
  if (!j.is_object()) return field_error("params", "expected an object, got " + shown(j));
  Params p;
  swarm::Params& s = p.swarm;
  GS_TRY(s.swarms, get_int32(j, "params", "n"));
  GS_TRY(s.particles, get_int32(j, "params", "k"));
  GS_TRY(s.migration_period, get_int32(j, "params", "P"));
  GS_TRY(s.refresh_gap, get_int32(j, "params", "m"));
  GS_TRY(s.w0, get_double(j, "params", "w0"));
  GS_TRY(s.w1, get_double(j, "params", "w1"));
  GS_TRY(s.c1, get_double(j, "params", "c1"));
  GS_TRY(s.c2, get_double(j, "params", "c2"));
  const json* names = nullptr;
  GS_TRY(names, member(j, "params", "dimensions"));
  if (!names->is_array()) return field_error("params.dimensions", "expected an array of strings, got " + shown(*names));
  for (std::size_t i = 0; i < names->size(); ++i) {
    const json& n = (*names)[i];
    if (!n.is_string()) {
      return field_error("params.dimensions[" + std::to_string(i) + "]", "expected a string, got " + shown(n));
    }
    s.names.push_back(n.get<std::string>());
  }
  GS_TRY(s.lower, get_doubles(j, "params", "lower"));
  GS_TRY(s.upper, get_doubles(j, "params", "upper"));
  const json* seed = nullptr;
  GS_TRY(seed, member(j, "params", "seed"));
  if (!seed->is_number_unsigned() && !(seed->is_number_integer() && seed->get<long long>() >= 0)) {
    return field_error("params.seed", "expected a non-negative integer, got " + shown(*seed));
  }
  s.seed = seed->get<std::uint64_t>();
  const json* stop = nullptr;
  GS_TRY(stop, member(j, "params", "stop"));
  if (!stop->is_object()) return field_error("params.stop", "expected an object, got " + shown(*stop));
  GS_TRY(s.max_iterations, get_int(*stop, "params.stop", "max_iterations"));
  if (stop->contains("max_evaluations")) GS_TRY(s.max_evaluations, get_int(*stop, "params.stop", "max_evaluations"));
  if (stop->contains("target_fitness")) GS_TRY(s.target_fitness, get_double(*stop, "params.stop", "target_fitness"));
  if (stop->contains("wall_seconds")) GS_TRY(p.wall_seconds, get_double(*stop, "params.stop", "wall_seconds"));
  GS_TRY(p.objective, get_string(j, "params", "objective"));
  // the rest of the swarm's settings; each may be left out and then has swarm::Params's default
  if (j.contains("algorithm")) {
    std::string name;
    GS_TRY(name, get_string(j, "params", "algorithm"));
    try {
      s.algorithm = swarm::parse_algorithm(name);
    } catch (const std::invalid_argument& ex) {
      return field_error("params.algorithm", ex.what());
    }
  }
  if (j.contains("algorithm_config")) {
    const json& ac = j["algorithm_config"];
    if (!ac.is_object()) return field_error("params.algorithm_config", "expected an object, got " + shown(ac));
    s.algorithm_config = ac.dump();
  }
  if (j.contains("pc_formula")) {
    std::string formula;
    GS_TRY(formula, get_string(j, "params", "pc_formula"));
    if (formula != "paper" && formula != "code")
      return field_error("params.pc_formula", "expected paper or code, got \"" + formula + "\"");
    s.pc_formula = formula == "code" ? swarm::PcFormula::code : swarm::PcFormula::paper;
  }
  if (j.contains("reset_on_improvement")) GS_TRY(s.reset_on_improvement, get_bool(j, "params", "reset_on_improvement"));
  if (j.contains("tournament_excludes_self"))
    GS_TRY(s.tournament_excludes_self, get_bool(j, "params", "tournament_excludes_self"));
  if (j.contains("adopt_migrant")) GS_TRY(s.adopt_migrant, get_bool(j, "params", "adopt_migrant"));
  if (j.contains("vmax_fraction")) GS_TRY(s.vmax_fraction, get_double(j, "params", "vmax_fraction"));
  if (j.contains("boundary")) {
    std::string boundary;
    GS_TRY(boundary, get_string(j, "params", "boundary"));
    try {
      s.boundary = swarm::parse_boundary(boundary);
    } catch (const std::invalid_argument& ex) {
      return field_error("params.boundary", ex.what());
    }
  }
  if (j.contains("init_lower")) GS_TRY(s.init_lower, get_doubles(j, "params", "init_lower"));
  if (j.contains("init_upper")) GS_TRY(s.init_upper, get_doubles(j, "params", "init_upper"));
  if (j.contains("start_position")) GS_TRY(s.start_position, get_doubles(j, "params", "start_position"));
  if (j.contains("timeouts")) {
    const json& t = j["timeouts"];
    if (!t.is_object()) return field_error("params.timeouts", "expected an object, got " + shown(t));
    if (t.contains("client_s")) GS_TRY(p.client_timeout_s, get_double(t, "params.timeouts", "client_s"));
    if (t.contains("swap_s")) GS_TRY(p.swap_timeout_s, get_double(t, "params.timeouts", "swap_s"));
    if (t.contains("master_s")) GS_TRY(p.master_timeout_s, get_double(t, "params.timeouts", "master_s"));
  }
  if (j.contains("objective_config")) {
    const json& oc = j["objective_config"];
    if (!oc.is_object()) return field_error("params.objective_config", "expected an object, got " + shown(oc));
    p.objective_config = oc.dump();
  }
  return p;
}

Result<ClusterBody> read_params(const json& j) {
  Params p;
  GS_TRY(p, read_params_object(j));
  return ClusterBody{std::move(p)};
}

Result<Measures> get_measures(const json& obj, std::string_view type, std::string_view key) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_object())
    return field_error(std::string(type) + "." + std::string(key), "expected an object of numbers");
  Measures m;
  for (const auto& [name, value] : it->items()) {
    if (!value.is_number())
      return field_error(std::string(type) + "." + std::string(key) + "." + name, "expected a number");
    m[name] = value.get<double>();
  }
  return m;
}

Result<PoolEntry> read_entry(const json& e, const std::string& name) {
  if (!e.is_object()) return field_error(name, "expected an object, got " + shown(e));
  PoolEntry pe;
  GS_TRY(pe.position, get_doubles(e, name, "position"));
  GS_TRY(pe.fitness, get_fitness(e, name, "fitness"));
  return pe;
}

Result<std::vector<PoolEntry>> read_entries(const json& j, std::string_view type, std::string_view key) {
  const json* entries = nullptr;
  GS_TRY(entries, member(j, type, key));
  if (!entries->is_array()) return field_error(join(type, key), "expected an array, got " + shown(*entries));
  std::vector<PoolEntry> out;
  for (std::size_t i = 0; i < entries->size(); ++i) {
    PoolEntry pe;
    GS_TRY(pe, read_entry((*entries)[i], join(type, key) + "[" + std::to_string(i) + "]"));
    out.push_back(std::move(pe));
  }
  return out;
}

Result<ClusterBody> read_welcome(const json& j) {
  Welcome w;
  GS_TRY(w.swarm_id, get_int32(j, "welcome", "swarm"));
  GS_TRY(w.client_id, get_int32(j, "welcome", "client"));
  GS_TRY(w.iteration, get_int32(j, "welcome", "iteration"));
  const json* params = nullptr;
  GS_TRY(params, member(j, "welcome", "params"));
  GS_TRY(w.params, read_params_object(*params));
  if (j.contains("pbest") && !j["pbest"].is_null()) {
    PoolEntry pe;
    GS_TRY(pe, read_entry(j["pbest"], "welcome.pbest"));
    w.pbest = std::move(pe);
  }
  if (j.contains("pool")) GS_TRY(w.pool, read_entries(j, "welcome", "pool"));
  if (j.contains("resync")) GS_TRY(w.resync, get_bool(j, "welcome", "resync"));
  return ClusterBody{std::move(w)};
}

Result<ClusterBody> read_body(const json& j, std::string_view type) {
  if (type == "hello") return read_hello(j);
  if (type == "params") return read_params(j);
  if (type == "pbest") {
    PBest b;
    GS_TRY(b.client_id, get_int32(j, type, "client"));
    GS_TRY(b.iteration, get_int32(j, type, "iteration"));
    GS_TRY(b.position, get_doubles(j, type, "position"));
    GS_TRY(b.fitness, get_fitness(j, type, "fitness"));
    if (j.contains("evaluated")) GS_TRY(b.evaluated, get_bool(j, type, "evaluated"));
    if (j.contains("seconds")) GS_TRY(b.seconds, get_double(j, type, "seconds"));
    if (j.contains("held")) GS_TRY(b.held, get_bool(j, type, "held"));
    if (j.contains("failure")) GS_TRY(b.failure, get_string(j, type, "failure"));
    if (j.contains("measures")) GS_TRY(b.measures, get_measures(j, type, "measures"));
    return ClusterBody{std::move(b)};
  }
  if (type == "resume") {
    Resume b;
    GS_TRY(b.iteration, get_int32(j, type, "iteration"));
    GS_TRY(b.evaluations, get_int(j, type, "evaluations"));
    GS_TRY(b.out_of_range, get_int(j, type, "out_of_range"));
    if (j.contains("failed")) GS_TRY(b.failed, get_int(j, type, "failed"));
    if (j.contains("state")) GS_TRY(b.state, get_string(j, type, "state"));
    if (j.contains("gbest") && !j["gbest"].is_null()) {
      PoolEntry pe;
      GS_TRY(pe, read_entry(j["gbest"], "resume.gbest"));
      b.gbest = std::move(pe);
    }
    return ClusterBody{std::move(b)};
  }
  if (type == "evaluate") {
    Evaluate b;
    GS_TRY(b.iteration, get_int32(j, type, "iteration"));
    GS_TRY(b.index, get_int32(j, type, "index"));
    GS_TRY(b.position, get_doubles(j, type, "position"));
    return ClusterBody{std::move(b)};
  }
  if (type == "fitness") {
    Fitness b;
    GS_TRY(b.client_id, get_int32(j, type, "client"));
    GS_TRY(b.iteration, get_int32(j, type, "iteration"));
    GS_TRY(b.index, get_int32(j, type, "index"));
    GS_TRY(b.fitness, get_fitness(j, type, "fitness"));
    if (j.contains("seconds")) GS_TRY(b.seconds, get_double(j, type, "seconds"));
    if (j.contains("failure")) GS_TRY(b.failure, get_string(j, type, "failure"));
    if (j.contains("measures")) GS_TRY(b.measures, get_measures(j, type, "measures"));
    return ClusterBody{std::move(b)};
  }
  if (type == "local_pool") {
    LocalPool b;
    GS_TRY(b.iteration, get_int32(j, type, "iteration"));
    GS_TRY(b.entries, read_entries(j, type, "entries"));
    return ClusterBody{std::move(b)};
  }
  if (type == "lbest") {
    LBest b;
    GS_TRY(b.swarm_id, get_int32(j, type, "swarm"));
    GS_TRY(b.round, get_int32(j, type, "round"));
    GS_TRY(b.position, get_doubles(j, type, "position"));
    GS_TRY(b.fitness, get_fitness(j, type, "fitness"));
    if (j.contains("evaluations")) GS_TRY(b.evaluations, get_int(j, type, "evaluations"));
    if (j.contains("wait_seconds")) GS_TRY(b.wait_seconds, get_double(j, type, "wait_seconds"));
    if (j.contains("fitness_seconds")) GS_TRY(b.fitness_seconds, get_double(j, type, "fitness_seconds"));
    if (j.contains("out_of_range")) GS_TRY(b.out_of_range, get_int(j, type, "out_of_range"));
    if (j.contains("failed")) GS_TRY(b.failed, get_int(j, type, "failed"));
    if (j.contains("state")) GS_TRY(b.state, get_string(j, type, "state"));
    if (j.contains("measures")) GS_TRY(b.measures, get_measures(j, type, "measures"));
    return ClusterBody{std::move(b)};
  }
  if (type == "welcome") return read_welcome(j);
  if (type == "gbest") {
    GBest b;
    GS_TRY(b.round, get_int32(j, type, "round"));
    GS_TRY(b.position, get_doubles(j, type, "position"));
    GS_TRY(b.fitness, get_fitness(j, type, "fitness"));
    return ClusterBody{std::move(b)};
  }
  if (type == "stop") {
    Stop b;
    GS_TRY(b.reason, get_string(j, type, "reason"));
    return ClusterBody{std::move(b)};
  }
  if (type == "heartbeat") return ClusterBody{Heartbeat{}};
  if (type == "error") {
    ErrorMessage b;
    GS_TRY(b.reason, get_string(j, type, "reason"));
    return ClusterBody{std::move(b)};
  }
  return field_error("type", "unknown message type \"" + std::string(type) + "\"");
}

// ---- validation -------------------------------------------------------------------------------

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  json j = v;
  return j.dump();
}

// +inf is allowed (it is "not evaluated yet" and goes on the wire as null)
std::optional<Error> check_measures(const Measures& m, const std::string& field) {
  if (m.size() > kMaxMeasures)
    return field_error(field, "more than " + std::to_string(kMaxMeasures) + " names (" + std::to_string(m.size()) + ")");
  for (const auto& [name, value] : m) {
    if (name.empty() || name.size() > 32) return field_error(field, "a name of 1 to 32 characters expected, got '" + name + "'");
    if (!std::isfinite(value)) return field_error(field + "." + name, "not a finite number");
  }
  return std::nullopt;
}

std::optional<Error> check_fitness(double f, const std::string& field) {
  if (std::isnan(f) || (std::isinf(f) && f < 0)) return field_error(field, "expected a finite number or +inf, got " + num(f));
  return std::nullopt;
}

std::optional<Error> check_seconds(double s, const std::string& field) {
  if (!std::isfinite(s) || s < 0.0) return field_error(field, "expected a finite number >= 0, got " + num(s));
  return std::nullopt;
}

std::optional<Error> check_position(const std::vector<double>& x, const std::string& field, std::size_t dimension) {
  if (x.empty()) return field_error(field, "position is empty");
  if (dimension != 0 && x.size() != dimension) {
    return field_error(field, "has " + std::to_string(x.size()) + " coordinates, expected " + std::to_string(dimension));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return field_error(field + "[" + std::to_string(i) + "]", "expected a finite number, got " + num(x[i]));
  }
  return std::nullopt;
}

std::optional<Error> check_at_least(long long v, long long min, std::string_view field) {
  if (v < min) return field_error(field, "must be >= " + std::to_string(min) + ", got " + std::to_string(v));
  return std::nullopt;
}

std::optional<Error> check_params(const Params& p) {
  // the swarm's settings: the swarm core's own validator, so that a message this accepts is a
  // run the core takes (its message names the setting: "particles = 1 is out of range ...")
  const swarm::Params& s = p.swarm;
  try {
    swarm::validate(s);
  } catch (const std::invalid_argument& e) {
    std::string reason = e.what();
    constexpr std::string_view kPrefix = "swarm params: ";
    if (reason.starts_with(kPrefix)) reason.erase(0, kPrefix.size());
    return field_error("params", reason);
  }
  // what the wire adds: a name per dimension, the objective, the wall budget, the timeouts
  const std::size_t d = s.lower.size();
  if (s.names.size() != d) {
    return field_error("params.dimensions", "has " + std::to_string(s.names.size()) + " names for " + std::to_string(d) +
                                                " dimensions");
  }
  for (std::size_t i = 0; i < d; ++i)
    if (s.names[i].empty()) return field_error("params.dimensions[" + std::to_string(i) + "]", "is empty");
  if (s.target_fitness > -std::numeric_limits<double>::infinity() && !std::isfinite(s.target_fitness)) {
    return field_error("params.stop.target_fitness", "expected a finite number, got " + num(s.target_fitness));
  }
  if (p.wall_seconds && !(std::isfinite(*p.wall_seconds) && *p.wall_seconds > 0.0)) {
    return field_error("params.stop.wall_seconds", "expected a finite number > 0, got " + num(*p.wall_seconds));
  }
  if (p.objective.empty()) return field_error("params.objective", "is empty");
  const std::pair<const char*, double> timeouts[] = {{"params.timeouts.client_s", p.client_timeout_s},
                                                     {"params.timeouts.swap_s", p.swap_timeout_s},
                                                     {"params.timeouts.master_s", p.master_timeout_s}};
  for (const auto& [name, v] : timeouts)
    if (!std::isfinite(v) || v <= 0.0) return field_error(name, "expected a finite number > 0, got " + num(v));
  const json oc = json::parse(p.objective_config, nullptr, false);
  if (!oc.is_object()) return field_error("params.objective_config", "is not the text of a JSON object");
  const json ac = json::parse(s.algorithm_config, nullptr, false);
  if (!ac.is_object()) return field_error("params.algorithm_config", "is not the text of a JSON object");
  return std::nullopt;
}

std::optional<Error> check_entries(const std::vector<PoolEntry>& entries, const std::string& prefix, std::size_t dim) {
  // every entry has the dimension of the first unless one was given
  std::size_t d = dim;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string name = prefix + "[" + std::to_string(i) + "]";
    if (auto e = check_position(entries[i].position, name + ".position", d)) return e;
    if (auto e = check_fitness(entries[i].fitness, name + ".fitness")) return e;
    d = entries[i].position.size();
  }
  return std::nullopt;
}

std::optional<Error> check_body(const ClusterBody& body, std::size_t dim) {
  if (const auto* p = std::get_if<Params>(&body)) return check_params(*p);
  if (const auto* b = std::get_if<PBest>(&body)) {
    if (auto e = check_position(b->position, "pbest.position", dim)) return e;
    if (auto e = check_seconds(b->seconds, "pbest.seconds")) return e;
    if (b->failure.size() > 64) return field_error("pbest.failure", "longer than 64 characters");
    if (auto e = check_measures(b->measures, "pbest.measures")) return e;
    return check_fitness(b->fitness, "pbest.fitness");
  }
  if (const auto* b = std::get_if<LBest>(&body)) {
    if (auto e = check_position(b->position, "lbest.position", dim)) return e;
    if (auto e = check_at_least(b->evaluations, 0, "lbest.evaluations")) return e;
    if (auto e = check_at_least(b->out_of_range, 0, "lbest.out_of_range")) return e;
    if (auto e = check_at_least(b->failed, 0, "lbest.failed")) return e;
    if (auto e = check_seconds(b->wait_seconds, "lbest.wait_seconds")) return e;
    if (auto e = check_seconds(b->fitness_seconds, "lbest.fitness_seconds")) return e;
    if (auto e = check_measures(b->measures, "lbest.measures")) return e;
    return check_fitness(b->fitness, "lbest.fitness");
  }
  if (const auto* b = std::get_if<Welcome>(&body)) {
    if (auto e = check_params(b->params)) return e;
    const swarm::Params& s = b->params.swarm;
    const std::size_t d = s.lower.size();
    if (auto e = check_at_least(b->iteration, 0, "welcome.iteration")) return e;
    if (b->client_id < 0 || b->client_id >= s.particles)
      return field_error("welcome.client", "expected 0 to k - 1, got " + std::to_string(b->client_id));
    if (b->pbest) {
      if (auto e = check_position(b->pbest->position, "welcome.pbest.position", d)) return e;
      if (auto e = check_fitness(b->pbest->fitness, "welcome.pbest.fitness")) return e;
    }
    if (swarm::is_generational(s.algorithm)) {
      if (b->resync || b->pbest || !b->pool.empty())
        return field_error("welcome.pool", "a generational algorithm's welcome carries no pbest, pool or resync");
      return std::nullopt;
    }
    if (b->resync && (b->iteration <= 0 || b->pbest || !b->pool.empty()))
      return field_error("welcome.resync", "a resync is at an iteration > 0 and carries no pbest or pool");
    if (b->iteration > 0 && !b->resync &&
        (!b->pbest || b->pool.size() != static_cast<std::size_t>(s.particles)))
      return field_error("welcome.pool", "a rejoin (iteration > 0) needs the pbest and k pool entries");
    return check_entries(b->pool, "welcome.pool", d);
  }
  if (const auto* b = std::get_if<Hello>(&body)) {
    if (b->client_id < -1) return field_error("hello.client", "must be >= -1, got " + std::to_string(b->client_id));
    if (b->swarm_id < 0) return field_error("hello.swarm", "must be >= 0, got " + std::to_string(b->swarm_id));
  }
  if (const auto* b = std::get_if<GBest>(&body)) {
    if (auto e = check_position(b->position, "gbest.position", dim)) return e;
    return check_fitness(b->fitness, "gbest.fitness");
  }
  if (const auto* b = std::get_if<LocalPool>(&body)) return check_entries(b->entries, "local_pool.entries", dim);
  if (const auto* b = std::get_if<Resume>(&body)) {
    if (auto e = check_at_least(b->iteration, 0, "resume.iteration")) return e;
    if (auto e = check_at_least(b->evaluations, 0, "resume.evaluations")) return e;
    if (auto e = check_at_least(b->failed, 0, "resume.failed")) return e;
    if (b->gbest) {
      if (auto e = check_position(b->gbest->position, "resume.gbest.position", dim)) return e;
      if (auto e = check_fitness(b->gbest->fitness, "resume.gbest.fitness")) return e;
    }
    return check_at_least(b->out_of_range, 0, "resume.out_of_range");
  }
  if (const auto* b = std::get_if<Evaluate>(&body)) {
    if (auto e = check_at_least(b->iteration, 0, "evaluate.iteration")) return e;
    if (auto e = check_at_least(b->index, 0, "evaluate.index")) return e;
    return check_position(b->position, "evaluate.position", dim);
  }
  if (const auto* b = std::get_if<Fitness>(&body)) {
    if (auto e = check_at_least(b->iteration, 0, "fitness.iteration")) return e;
    if (auto e = check_at_least(b->index, 0, "fitness.index")) return e;
    if (auto e = check_seconds(b->seconds, "fitness.seconds")) return e;
    if (b->failure.size() > 64) return field_error("fitness.failure", "longer than 64 characters");
    if (auto e = check_measures(b->measures, "fitness.measures")) return e;
    return check_fitness(b->fitness, "fitness.fitness");
  }
  return std::nullopt;
}

}  // namespace

std::string_view cluster_type(const ClusterBody& body) {
  static constexpr std::string_view kNames[] = {"hello", "params",  "pbest",  "local_pool", "lbest",
                                                "gbest", "stop",    "heartbeat", "error",    "welcome",
                                                "resume", "evaluate", "fitness"};
  static_assert(std::size(kNames) == std::variant_size_v<ClusterBody>);
  return kNames[body.index()];
}

std::optional<Error> validate(const ClusterMessage& message, std::size_t dimension) {
  if (message.version != kClusterProtocolVersion) {
    return field_error("version", "expected " + std::to_string(kClusterProtocolVersion) + ", got " +
                                      std::to_string(message.version));
  }
  if (message.token.empty()) return field_error("token", "is empty");
  return check_body(message.body, dimension);
}

std::string to_json(const ClusterMessage& message) {
  if (auto e = validate(message)) throw std::invalid_argument("to_json: " + e->message());
  json j;
  j["type"] = cluster_type(message.body);
  j["version"] = message.version;
  j["token"] = message.token;
  struct Writer {
    json& j;
    static json entry(const PoolEntry& e) { return json{{"position", e.position}, {"fitness", fitness_json(e.fitness)}}; }
    static json entries(const std::vector<PoolEntry>& es) {
      json out = json::array();
      for (const auto& e : es) out.push_back(entry(e));
      return out;
    }
    static void params(json& j, const Params& p) {
      const swarm::Params& s = p.swarm;
      j["n"] = s.swarms;
      j["k"] = s.particles;
      j["P"] = s.migration_period;
      j["m"] = s.refresh_gap;
      j["w0"] = s.w0;
      j["w1"] = s.w1;
      j["c1"] = s.c1;
      j["c2"] = s.c2;
      j["dimensions"] = s.names;
      j["lower"] = s.lower;
      j["upper"] = s.upper;
      j["seed"] = s.seed;
      json stop = {{"max_iterations", s.max_iterations}, {"max_evaluations", s.max_evaluations}};
      if (s.target_fitness > -std::numeric_limits<double>::infinity()) stop["target_fitness"] = s.target_fitness;
      if (p.wall_seconds) stop["wall_seconds"] = *p.wall_seconds;
      j["stop"] = stop;
      j["objective"] = p.objective;
      j["algorithm"] = swarm::to_string(s.algorithm);
      if (s.algorithm_config != "{}") j["algorithm_config"] = json::parse(s.algorithm_config);
      j["pc_formula"] = s.pc_formula == swarm::PcFormula::code ? "code" : "paper";
      j["reset_on_improvement"] = s.reset_on_improvement;
      j["tournament_excludes_self"] = s.tournament_excludes_self;
      j["adopt_migrant"] = s.adopt_migrant;
      j["vmax_fraction"] = s.vmax_fraction;
      // left out when it is the default, for peers that predate it
      if (s.boundary != swarm::Boundary::skip) j["boundary"] = swarm::to_string(s.boundary);
      if (!s.init_lower.empty()) j["init_lower"] = s.init_lower;
      if (!s.init_upper.empty()) j["init_upper"] = s.init_upper;
      if (!s.start_position.empty()) j["start_position"] = s.start_position;
      j["objective_config"] = json::parse(p.objective_config);
      j["timeouts"] = {{"client_s", p.client_timeout_s}, {"swap_s", p.swap_timeout_s}, {"master_s", p.master_timeout_s}};
    }
    void operator()(const Welcome& w) const {
      j["swarm"] = w.swarm_id;
      j["client"] = w.client_id;
      j["iteration"] = w.iteration;
      json p;
      params(p, w.params);
      j["params"] = p;
      if (w.pbest) j["pbest"] = entry(*w.pbest);
      j["pool"] = entries(w.pool);
      if (w.resync) j["resync"] = true;
    }
    void operator()(const Resume& b) const {
      j["iteration"] = b.iteration;
      j["evaluations"] = b.evaluations;
      j["out_of_range"] = b.out_of_range;
      if (b.failed != 0) j["failed"] = b.failed;
      if (!b.state.empty()) j["state"] = b.state;
      if (b.gbest) j["gbest"] = entry(*b.gbest);
    }
    void operator()(const Evaluate& b) const {
      j["iteration"] = b.iteration;
      j["index"] = b.index;
      j["position"] = b.position;
    }
    void operator()(const Fitness& b) const {
      j["client"] = b.client_id;
      j["iteration"] = b.iteration;
      j["index"] = b.index;
      j["fitness"] = fitness_json(b.fitness);
      j["seconds"] = b.seconds;
      if (!b.failure.empty()) j["failure"] = b.failure;
      if (!b.measures.empty()) j["measures"] = b.measures;
    }
    void operator()(const Hello& h) const {
      j["role"] = h.role == Role::master ? "master" : h.role == Role::swap ? "swap" : "client";
      j["swarm"] = h.swarm_id;
      j["client"] = h.client_id;
    }
    void operator()(const Params& p) const { params(j, p); }
    void operator()(const PBest& b) const {
      j["client"] = b.client_id;
      j["iteration"] = b.iteration;
      j["position"] = b.position;
      j["fitness"] = fitness_json(b.fitness);
      j["evaluated"] = b.evaluated;
      j["seconds"] = b.seconds;
      if (b.held) j["held"] = true;
      if (!b.failure.empty()) j["failure"] = b.failure;
      if (!b.measures.empty()) j["measures"] = b.measures;
    }
    void operator()(const LocalPool& b) const {
      j["iteration"] = b.iteration;
      j["entries"] = entries(b.entries);
    }
    void operator()(const LBest& b) const {
      j["swarm"] = b.swarm_id;
      j["round"] = b.round;
      j["position"] = b.position;
      j["fitness"] = fitness_json(b.fitness);
      j["evaluations"] = b.evaluations;
      j["wait_seconds"] = b.wait_seconds;
      j["fitness_seconds"] = b.fitness_seconds;
      j["out_of_range"] = b.out_of_range;
      if (b.failed != 0) j["failed"] = b.failed;
      if (!b.state.empty()) j["state"] = b.state;
      if (!b.measures.empty()) j["measures"] = b.measures;
    }
    void operator()(const GBest& b) const {
      j["round"] = b.round;
      j["position"] = b.position;
      j["fitness"] = fitness_json(b.fitness);
    }
    void operator()(const Stop& b) const { j["reason"] = b.reason; }
    void operator()(const Heartbeat&) const {}
    void operator()(const ErrorMessage& b) const { j["reason"] = b.reason; }
  };
  std::visit(Writer{j}, message.body);
  return j.dump();
}

Result<ClusterMessage> parse_cluster_message(std::string_view json_text, std::size_t dimension) {
  // JSON syntax, with the byte offset of a syntax error
  json j;
  try {
    j = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    return Error{e.byte, "", std::string("not valid JSON: ") + e.what()};
  } catch (const std::exception& e) {
    return Error{0, "", std::string("not valid JSON: ") + e.what()};
  }
  if (!j.is_object()) return field_error("", "expected a JSON object, got " + shown(j));

  // envelope, then the body its type names
  ClusterMessage m;
  std::string type;
  GS_TRY(type, get_string(j, "", "type"));
  GS_TRY(m.version, get_int32(j, "", "version"));
  GS_TRY(m.token, get_string(j, "", "token"));
  GS_TRY(m.body, read_body(j, type));
  if (auto e = validate(m, dimension)) return std::move(*e);
  return m;
}

}  // namespace gs::proto
