#include "common/swarm/generational.hpp"

#include "common/swarm/rng.hpp"

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <nlohmann/json.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/s11n.hpp>

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gs::swarm::detail {

// the positions a generation asks for and, once the clients have evaluated them, their values
struct Tape {
  bool recording = true;
  std::vector<pagmo::vector_double> asked;
  std::vector<double> told;
  std::size_t next = 0;
};

// the swarm's pagmo problem: records what an evolve asks (ask) or replays the clients' values
// in the same order (tell); see the file comment of generational.hpp
struct ReplayProblem {
  std::vector<double> lower;
  std::vector<double> upper;
  std::shared_ptr<Tape> tape;  // not serialized: a loaded swarm links its own

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (!tape) throw std::logic_error("ReplayProblem: no tape");
    if (tape->recording) {
      tape->asked.push_back(x);
      return {0.0};
    }
    if (tape->next >= tape->asked.size() || tape->asked[tape->next] != x)
      throw std::logic_error("Generational::tell: the algorithm asked for position " + std::to_string(tape->next) +
                             " other coordinates than it did in ask() (not one generation per call?)");
    return {tape->told[tape->next++]};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower, upper}; }
  std::string get_name() const { return "gaitswarm replay"; }
  template <typename Archive>
  void serialize(Archive& ar, unsigned) {
    ar & lower;
    ar & upper;
  }
};

// an objective as pagmo's problem, evaluated inside evolve (pagmo2's own run)
struct ObjectiveProblem {
  std::vector<double> lower;
  std::vector<double> upper;
  std::function<double(std::span<const double>)> objective;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {objective(x)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower, upper}; }
};

}  // namespace gs::swarm::detail

PAGMO_S11N_PROBLEM_EXPORT(gs::swarm::detail::ReplayProblem)

namespace gs::swarm {

using nlohmann::json;

namespace {

// ---- settings -------------------------------------------------------------------------------

enum class Kind { real, integer, boolean };

// one setting of a pagmo algorithm: its pagmo name, our default and the values allowed
struct Setting {
  const char* name;
  Kind kind;
  double value;        // default (booleans: 0 or 1)
  double lo;
  double hi;
  bool open_lo;        // lo itself is not allowed
  bool auto_value;     // -1 is allowed too: pagmo sets it from the dimension and population
};

// a pagmo setting the round-by-round drive sets itself, and why
struct Fixed {
  const char* name;
  const char* reason;
};

// NOTE: what pagmo is told for a position not evaluated: the largest finite double, which ranks
// as +inf would (after every real value), because Boost's text archive writes an infinity it
// cannot read back
constexpr double kWorst = std::numeric_limits<double>::max();

// NOTE: the defaults are pagmo's, except force_bounds (pagmo: false): true keeps CMA-ES and xNES
// inside the search range, which the walk needs and where the other algorithms stay by their own
// rules (SaDE redraws a coordinate outside, generational PSO stops at the bound)
const std::vector<Setting>& settings_of(Algorithm a) {
  static const std::vector<Setting> cmaes = {
      {"cc", Kind::real, -1, 0, 1, false, true},     {"cs", Kind::real, -1, 0, 1, false, true},
      {"c1", Kind::real, -1, 0, 1, false, true},     {"cmu", Kind::real, -1, 0, 1, false, true},
      {"sigma0", Kind::real, 0.5, 0, 1, true, false}, {"force_bounds", Kind::boolean, 1, 0, 1, false, false}};
  static const std::vector<Setting> xnes = {
      {"eta_mu", Kind::real, -1, 0, 1, true, true},    {"eta_sigma", Kind::real, -1, 0, 1, true, true},
      {"eta_b", Kind::real, -1, 0, 1, true, true},     {"sigma0", Kind::real, -1, 0, 1, true, true},
      {"force_bounds", Kind::boolean, 1, 0, 1, false, false}};
  static const std::vector<Setting> sade = {{"variant", Kind::integer, 2, 1, 18, false, false},
                                            {"variant_adptv", Kind::integer, 1, 1, 1, false, false}};
  static const std::vector<Setting> pso_gen = {
      {"omega", Kind::real, 0.7298, 0, 1, false, false},   {"eta1", Kind::real, 2.05, 0, 4, false, false},
      {"eta2", Kind::real, 2.05, 0, 4, false, false},      {"max_vel", Kind::real, 0.5, 0, 1, true, false},
      {"variant", Kind::integer, 5, 1, 6, false, false},   {"neighb_type", Kind::integer, 2, 1, 4, false, false},
      {"neighb_param", Kind::integer, 4, 1, 1e9, false, false}};
  static const std::vector<Setting> none;
  switch (a) {
    case Algorithm::cmaes: return cmaes;
    case Algorithm::xnes: return xnes;
    case Algorithm::sade: return sade;
    case Algorithm::pso_gen: return pso_gen;
    default: return none;
  }
}

constexpr Fixed kFixed[] = {
    {"gen", "one generation per round: the run's iterations or evaluations say how many"},
    {"memory", "always true: the algorithm keeps its state from round to round"},
    {"seed", "drawn from the run's seed and the swarm (pagmo_seed)"},
    {"ftol", "the run's stop criterion (iterations, evaluations, target) ends a run, not pagmo's own stop"},
    {"xtol", "the run's stop criterion (iterations, evaluations, target) ends a run, not pagmo's own stop"},
    {"verbosity", "pagmo's screen log is not used; the master's history is the log"},
};

// the smallest population pagmo's evolve accepts
int min_population(Algorithm a) {
  switch (a) {
    case Algorithm::cmaes: return 5;
    case Algorithm::xnes: return 4;
    case Algorithm::sade: return 7;
    default: return 2;
  }
}

std::string text(double x) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  return std::string(buf, end);
}

[[noreturn]] void refuse(const std::string& key, const std::string& what) {
  throw std::invalid_argument("swarm params: algorithm_config." + key + " " + what);
}

std::string allowed(const Setting& s) {
  if (s.kind == Kind::boolean) return "true or false";
  std::string r = s.open_lo ? "greater than " + text(s.lo) + " and at most " + text(s.hi)
                            : (s.lo == s.hi ? text(s.lo) + " only" : text(s.lo) + " to " + text(s.hi));
  if (s.auto_value) r += ", or -1: pagmo's automatic value";
  return r;
}

// the checked value of setting `s` in `config` (its default when absent)
double value_of(const Setting& s, const json& config) {
  if (!config.contains(s.name)) return s.value;
  const json& v = config[s.name];
  if (s.kind == Kind::boolean) {
    if (!v.is_boolean()) refuse(s.name, "= " + v.dump() + " is not true or false");
    return v.get<bool>() ? 1.0 : 0.0;
  }
  if (!v.is_number() || (s.kind == Kind::integer && !v.is_number_integer()))
    refuse(s.name, "= " + v.dump() + " is not " + (s.kind == Kind::integer ? "an integer" : "a number"));
  const double x = v.get<double>();
  const bool in = std::isfinite(x) && (s.open_lo ? x > s.lo : x >= s.lo) && x <= s.hi;
  if (!in && !(s.auto_value && x == -1.0)) {
    std::string why = "= " + v.dump() + " is out of range (allowed: " + allowed(s) + ")";
    if (std::string_view(s.name) == "variant_adptv")
      why += "; variant_adptv 2 (iDE) draws F and CR from other individuals' values updated within the "
             "generation, so a generation's trials depend on its own values: not one generation per round";
    refuse(s.name, why);
  }
  return x;
}

// algorithm_config parsed and checked, with every default filled in
json resolve(const Params& p) {
  const json config = json::parse(p.algorithm_config, nullptr, false);
  if (!config.is_object()) throw std::invalid_argument("swarm params: algorithm_config is not the text of a JSON object");
  if (!is_generational(p.algorithm)) {
    if (!config.empty())
      throw std::invalid_argument("swarm params: algorithm_config: " + std::string(to_string(p.algorithm)) +
                                  " takes no algorithm_config (its settings are c1, c2, w0, w1, ...)");
    return json::object();
  }
  const auto& list = settings_of(p.algorithm);
  const std::string name(to_string(p.algorithm));
  for (const auto& [key, value] : config.items()) {
    for (const auto& f : kFixed)
      if (key == f.name) refuse(key, "is not a setting here: " + std::string(f.reason));
    bool known = false;
    std::string names;
    for (const auto& s : list) {
      known = known || key == s.name;
      if (!names.empty()) names += ", ";
      names += s.name;
    }
    if (!known) refuse(key, "is not a setting of " + name + " (its settings: " + names + ")");
  }
  if (p.particles < min_population(p.algorithm))
    throw std::invalid_argument("swarm params: particles = " + std::to_string(p.particles) + " is below " + name +
                                "'s minimum population of " + std::to_string(min_population(p.algorithm)));
  json out = json::object();
  for (const auto& s : list) {
    const double v = value_of(s, config);
    if (s.kind == Kind::boolean) out[s.name] = v != 0.0;
    else if (s.kind == Kind::integer) out[s.name] = static_cast<std::int64_t>(v);
    else out[s.name] = v;
  }
  return out;
}

double real(const json& s, const char* key) { return s.at(key).get<double>(); }
unsigned whole(const json& s, const char* key) { return s.at(key).get<unsigned>(); }

// pagmo's algorithm with the resolved settings, `gen` generations per evolve (ours: 1), with memory
pagmo::algorithm make_algorithm(Algorithm a, const json& s, unsigned seed, unsigned gen = 1) {
  try {
    switch (a) {
      case Algorithm::cmaes:
        return pagmo::algorithm{pagmo::cmaes(gen, real(s, "cc"), real(s, "cs"), real(s, "c1"), real(s, "cmu"),
                                             real(s, "sigma0"), 0.0, 0.0, true, s.at("force_bounds").get<bool>(), seed)};
      case Algorithm::xnes:
        return pagmo::algorithm{pagmo::xnes(gen, real(s, "eta_mu"), real(s, "eta_sigma"), real(s, "eta_b"),
                                            real(s, "sigma0"), 0.0, 0.0, true, s.at("force_bounds").get<bool>(), seed)};
      case Algorithm::sade:
        return pagmo::algorithm{pagmo::sade(gen, whole(s, "variant"), whole(s, "variant_adptv"), 0.0, 0.0, true, seed)};
      case Algorithm::pso_gen:
        return pagmo::algorithm{pagmo::pso_gen(gen, real(s, "omega"), real(s, "eta1"), real(s, "eta2"),
                                               real(s, "max_vel"), whole(s, "variant"), whole(s, "neighb_type"),
                                               whole(s, "neighb_param"), true, seed)};
      default: break;
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("swarm params: algorithm_config: pagmo's " + std::string(to_string(a)) +
                                " refuses the settings: " + e.what());
  }
  throw std::invalid_argument("Generational: " + std::string(to_string(a)) + " is not a generational algorithm");
}

json entry_json(const PoolEntry& e) {
  return json{{"position", e.position}, {"fitness", std::isinf(e.fitness) ? json(nullptr) : json(e.fitness)}};
}

}  // namespace

void check_generational_settings(const Params& params) { (void)resolve(params); }

std::string resolved_settings(const Params& params) { return resolve(params).dump(); }

unsigned pagmo_seed(std::uint64_t seed, int swarm) {
  Rng rng(swap_key(seed, swarm) ^ 0x9a6d05eedULL);
  return static_cast<unsigned>(rng.next() >> 32);
}

PoolEntry pagmo_reference(const Params& params, const std::function<double(std::span<const double>)>& objective,
                          unsigned calls, unsigned generations) {
  validate(params);
  json s = resolve(params);
  pagmo::population pop(pagmo::problem{detail::ObjectiveProblem{params.lower, params.upper, objective}}, 0u, 1u);
  for (int j = 0; j < params.particles; ++j) {
    const Particle particle(params, ParticleId{0, j});
    const std::vector<double> x(particle.position().begin(), particle.position().end());
    pop.push_back(x, {objective(x)});
  }
  pagmo::algorithm algorithm = make_algorithm(params.algorithm, s, pagmo_seed(params.seed, 0), generations);
  for (unsigned c = 0; c < calls; ++c) pop = algorithm.evolve(pop);
  return PoolEntry{pop.champion_x(), pop.champion_f()[0]};
}

// ---- the swarm ------------------------------------------------------------------------------------

struct Generational::Impl {
  Params params;
  int swarm = 0;
  std::shared_ptr<detail::Tape> tape = std::make_shared<detail::Tape>();
  pagmo::algorithm algorithm;
  pagmo::population population;
  std::int64_t round = 0;
  PoolEntry best;
  std::vector<std::vector<double>> asked;
  bool asking = false;

  Impl(const Params& p, int s) : params(p), swarm(s) {
    validate(params);
    if (swarm < 0 || swarm >= params.swarms)
      throw std::invalid_argument("Generational: swarm " + std::to_string(swarm) + " is not below " +
                                  std::to_string(params.swarms));
    algorithm = make_algorithm(params.algorithm, resolve(params), pagmo_seed(params.seed, swarm));
    population = pagmo::population(pagmo::problem{detail::ReplayProblem{params.lower, params.upper, tape}}, 0u,
                                   pagmo_seed(params.seed, swarm) ^ 1u);
    const Particle first(params, ParticleId{swarm, 0});
    best.position.assign(first.position().begin(), first.position().end());
  }

  // the initial population: the CLPSO particles' initial positions
  void ask_initial() {
    asked.clear();
    for (int j = 0; j < params.particles; ++j) {
      const Particle particle(params, ParticleId{swarm, j});
      asked.emplace_back(particle.position().begin(), particle.position().end());
    }
  }

  // one generation of a copy with the tape recording; the copy is dropped
  void ask_generation() {
    tape->recording = true;
    tape->asked.clear();
    {
      pagmo::algorithm copy = algorithm;
      (void)copy.evolve(population);
    }
    if (tape->asked.size() != static_cast<std::size_t>(params.particles))
      throw std::logic_error("Generational::ask: " + std::string(to_string(params.algorithm)) + " asked for " +
                             std::to_string(tape->asked.size()) + " positions, expected one generation of " +
                             std::to_string(params.particles));
    asked.assign(tape->asked.begin(), tape->asked.end());
  }
};

Generational::Generational(const Params& params, int swarm) : impl_(std::make_unique<Impl>(params, swarm)) {}

Generational::Generational(const Params& params, int swarm, const std::string& state)
    : impl_(std::make_unique<Impl>(params, swarm)) {
  auto& m = *impl_;
  const json j = json::parse(state, nullptr, false);
  if (!j.is_object() || j.value("format", 0) != 1)
    throw std::invalid_argument("Generational: the state is not a saved swarm (format 1)");
  const std::string name(to_string(params.algorithm));
  if (j.value("algorithm", std::string()) != name || j.value("particles", 0) != params.particles ||
      j.value("dimension", 0) != params.dimension() || j.value("swarm", -1) != swarm)
    throw std::invalid_argument("Generational: the state is of another swarm (" + j.value("algorithm", std::string("?")) +
                                ", swarm " + std::to_string(j.value("swarm", -1)) + ", " +
                                std::to_string(j.value("particles", 0)) + " x " + std::to_string(j.value("dimension", 0)) +
                                "), not of " + name + " swarm " + std::to_string(swarm) + ", " +
                                std::to_string(params.particles) + " x " + std::to_string(params.dimension()));
  try {
    std::istringstream in(j.at("archive").get<std::string>());
    boost::archive::text_iarchive archive(in);
    archive >> m.algorithm >> m.population;
    m.round = j.at("round").get<std::int64_t>();
    m.best.position = j.at("best").at("position").get<std::vector<double>>();
    const json& f = j.at("best").at("fitness");
    m.best.fitness = f.is_null() ? std::numeric_limits<double>::infinity() : f.get<double>();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("Generational: the state does not read back: ") + e.what());
  }
  // the loaded problem gets this swarm's tape
  auto* problem = m.population.get_problem().extract<detail::ReplayProblem>();
  if (problem == nullptr) throw std::invalid_argument("Generational: the state's problem is not a replay problem");
  problem->tape = m.tape;
}

Generational::Generational(Generational&&) noexcept = default;
Generational& Generational::operator=(Generational&&) noexcept = default;
Generational::~Generational() = default;

const std::vector<std::vector<double>>& Generational::ask() {
  auto& m = *impl_;
  if (!m.asking) {
    if (m.round == 0) m.ask_initial();
    else m.ask_generation();
    m.asking = true;
  }
  return m.asked;
}

void Generational::tell(std::span<const std::optional<double>> values) {
  auto& m = *impl_;
  if (!m.asking) throw std::logic_error("Generational::tell: nothing was asked");
  if (values.size() != m.asked.size())
    throw std::invalid_argument("Generational::tell: " + std::to_string(values.size()) + " values for " +
                                std::to_string(m.asked.size()) + " positions");

  // the values as pagmo minimises them, not evaluated (or NaN, +inf) as kWorst; and the best so far
  std::vector<double> f(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const bool real_value = values[i] && std::isfinite(*values[i]);
    f[i] = real_value ? *values[i] : kWorst;
    if (real_value && f[i] < m.best.fitness) m.best = PoolEntry{m.asked[i], f[i]};
  }

  // round 0 fills the population; later rounds replay the generation into the real algorithm
  if (m.round == 0) {
    for (std::size_t i = 0; i < f.size(); ++i) m.population.push_back(m.asked[i], {f[i]});
  } else {
    m.tape->recording = false;
    m.tape->told = f;
    m.tape->next = 0;
    m.population = m.algorithm.evolve(m.population);
    if (m.tape->next != m.asked.size())
      throw std::logic_error("Generational::tell: the algorithm asked for " + std::to_string(m.tape->next) + " of the " +
                             std::to_string(m.asked.size()) + " positions it asked for in ask()");
  }
  ++m.round;
  m.asking = false;
}

bool Generational::accept_migrant(const PoolEntry& migrant) {
  auto& m = *impl_;
  if (m.params.algorithm == Algorithm::cmaes || m.params.algorithm == Algorithm::xnes) return false;
  if (m.asking) throw std::logic_error("Generational::accept_migrant: between ask and tell");
  if (migrant.position.size() != static_cast<std::size_t>(m.params.dimension()))
    throw std::invalid_argument("Generational::accept_migrant: the migrant has " + std::to_string(migrant.position.size()) +
                                " coordinates, expected " + std::to_string(m.params.dimension()));
  if (m.population.size() == 0 || migrant.position == m.best.position) return false;
  const auto worst = m.population.worst_idx();
  if (!(migrant.fitness < m.population.get_f()[worst][0])) return false;
  m.population.set_xf(worst, migrant.position, {migrant.fitness});
  if (migrant.fitness < m.best.fitness) m.best = migrant;
  return true;
}

const PoolEntry& Generational::best() const { return impl_->best; }

std::int64_t Generational::round() const { return impl_->round; }

std::string Generational::save() const {
  const auto& m = *impl_;
  if (m.asking) throw std::logic_error("Generational::save: between ask and tell");
  std::ostringstream out;
  {
    boost::archive::text_oarchive archive(out);
    archive << m.algorithm << m.population;
  }
  json j;
  j["format"] = 1;
  j["algorithm"] = to_string(m.params.algorithm);
  j["swarm"] = m.swarm;
  j["particles"] = m.params.particles;
  j["dimension"] = m.params.dimension();
  j["round"] = m.round;
  j["best"] = entry_json(m.best);
  j["archive"] = out.str();
  return j.dump();
}

}  // namespace gs::swarm
