#include "common/swarm/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace gs::swarm {
namespace {

constexpr Algorithm kAlgorithms[] = {Algorithm::clpso, Algorithm::pso,  Algorithm::cmaes,
                                     Algorithm::xnes,  Algorithm::sade, Algorithm::pso_gen};

// the shortest text that reads back as `x` ("0.1", "-inf", "nan")
std::string text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x < 0 ? "-inf" : "inf";
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  return std::string(buf, end);
}

std::string text(std::int64_t x) { return std::to_string(x); }
std::string text(std::size_t x) { return std::to_string(x); }

template <typename T>
[[noreturn]] void reject(std::string_view field, T value, std::string_view allowed) {
  throw std::invalid_argument("swarm params: " + std::string(field) + " = " + text(value) +
                              " is out of range (allowed: " + std::string(allowed) + ")");
}

void check_int(std::string_view field, std::int64_t value, std::int64_t lo, std::int64_t hi) {
  if (value < lo || value > hi)
    reject(field, value, std::to_string(lo) + " to " + std::to_string(hi));
}

void check_real(std::string_view field, double value, double lo, double hi, bool open_lo) {
  const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && value <= hi;
  if (!ok)
    reject(field, value,
           (open_lo ? "greater than " : "") + text(lo) + (open_lo ? " and at most " : " to ") + text(hi));
}

std::string indexed(std::string_view field, std::size_t d) {
  return std::string(field) + "[" + std::to_string(d) + "]";
}

// checks one pair of bound vectors of dimension `dim`
void check_bounds(std::string_view lo_name, const std::vector<double>& lo,
                  std::string_view hi_name, const std::vector<double>& hi, std::size_t dim) {
  if (lo.size() != dim)
    reject(std::string(lo_name) + ".size()", lo.size(), std::to_string(dim) + ", one per dimension");
  if (hi.size() != dim)
    reject(std::string(hi_name) + ".size()", hi.size(), std::to_string(dim) + ", one per dimension");
  for (std::size_t d = 0; d < dim; ++d) {
    if (!std::isfinite(lo[d])) reject(indexed(lo_name, d), lo[d], "a finite number");
    if (!(std::isfinite(hi[d]) && hi[d] > lo[d]))
      reject(indexed(hi_name, d), hi[d], "a finite number above " + indexed(lo_name, d) + " = " + text(lo[d]));
  }
}

}  // namespace

void validate(const Params& p) {
  // population shape and schedule
  check_int("swarms", p.swarms, 1, 10000);
  check_int("particles", p.particles, 2, 100000);
  check_int("migration_period", p.migration_period, 1, 1000000000);
  check_int("refresh_gap", p.refresh_gap, 1, 1000000000);

  // coefficients
  check_real("w0", p.w0, 0.0, 1.0, false);
  check_real("w1", p.w1, 0.0, 1.0, false);
  check_real("c1", p.c1, 0.0, 4.0, false);
  check_real("c2", p.c2, 0.0, 4.0, false);
  check_real("vmax_fraction", p.vmax_fraction, 0.0, 1.0, true);

  // search and initialisation ranges
  if (p.lower.empty()) reject("lower.size()", std::size_t{0}, "at least 1 dimension");
  const std::size_t dim = p.lower.size();
  check_bounds("lower", p.lower, "upper", p.upper, dim);
  if (!p.init_lower.empty() || !p.init_upper.empty()) {
    check_bounds("init_lower", p.init_lower, "init_upper", p.init_upper, dim);
    for (std::size_t d = 0; d < dim; ++d) {
      const std::string allowed = "inside the search range " + text(p.lower[d]) + " to " + text(p.upper[d]);
      if (p.init_lower[d] < p.lower[d]) reject(indexed("init_lower", d), p.init_lower[d], allowed);
      if (p.init_upper[d] > p.upper[d]) reject(indexed("init_upper", d), p.init_upper[d], allowed);
    }
  }
  if (!p.start_position.empty()) {
    if (p.start_position.size() != dim)
      reject("start_position.size()", p.start_position.size(), "0 or " + std::to_string(dim) + ", one per dimension");
    for (std::size_t d = 0; d < dim; ++d)
      if (!(p.start_position[d] >= p.lower[d] && p.start_position[d] <= p.upper[d]))
        reject(indexed("start_position", d), p.start_position[d],
               "inside the search range " + text(p.lower[d]) + " to " + text(p.upper[d]));
  }
  if (!p.names.empty() && p.names.size() != dim)
    reject("names.size()", p.names.size(), "0 or " + std::to_string(dim) + ", one per dimension");

  // stop criterion
  check_int("max_iterations", p.max_iterations, 0, std::numeric_limits<std::int64_t>::max());
  check_int("max_evaluations", p.max_evaluations, 0, std::numeric_limits<std::int64_t>::max());
  if (p.max_iterations == 0 && p.max_evaluations == 0)
    reject("max_iterations and max_evaluations", std::int64_t{0}, "at least one of them positive");
  if (std::isnan(p.target_fitness)) reject("target_fitness", p.target_fitness, "any number but NaN");
}

Params with_variant(Params params, Variant variant) {
  switch (variant) {
    case Variant::paper:
      params.pc_formula = PcFormula::paper;
      params.refresh_gap = 7;
      params.reset_on_improvement = true;
      params.w1 = 0.4;
      params.tournament_excludes_self = true;
      break;
    case Variant::code:
      params.pc_formula = PcFormula::code;
      params.refresh_gap = 5;
      params.reset_on_improvement = false;
      params.w1 = 0.2;
      params.tournament_excludes_self = false;
      break;
  }
  return params;
}

Params default_params(Algorithm algorithm) {
  Params params;
  params.algorithm = algorithm;
  // PSO-w of the CLPSO paper's tables: w 0.9 -> 0.4, c1 = c2
  if (algorithm == Algorithm::pso) {
    params.c2 = 1.49445;
    params.w1 = 0.4;
  }
  return params;
}

double learning_probability(PcFormula formula, int index, int particles) {
  if (particles < 2 || index < 0 || index >= particles)
    throw std::invalid_argument("learning_probability: index " + std::to_string(index) +
                                " of " + std::to_string(particles) + " particles");
  const double frac = static_cast<double>(index) / static_cast<double>(particles - 1);
  switch (formula) {
    case PcFormula::paper:
      return 0.05 + 0.45 * std::expm1(10.0 * frac) / std::expm1(10.0);
    case PcFormula::code:
      return 0.5 * std::expm1(5.0 * frac) / std::expm1(5.0);
  }
  return 0.0;
}

std::int64_t inertia_horizon(const Params& params) {
  std::int64_t horizon = std::numeric_limits<std::int64_t>::max();
  if (params.max_iterations > 0) horizon = params.max_iterations;
  if (params.max_evaluations > 0) {
    const std::int64_t per_round = std::int64_t{params.swarms} * params.particles;
    horizon = std::min(horizon, std::max<std::int64_t>(1, params.max_evaluations / per_round));
  }
  return horizon == std::numeric_limits<std::int64_t>::max() ? 1 : horizon;
}

double inertia(const Params& params, std::int64_t iteration) {
  const std::int64_t horizon = inertia_horizon(params);
  const double frac = static_cast<double>(std::clamp<std::int64_t>(iteration, 0, horizon)) /
                      static_cast<double>(horizon);
  return params.w0 - (params.w0 - params.w1) * frac;
}

double init_lower(const Params& params, int d) {
  const auto i = static_cast<std::size_t>(d);
  return params.init_lower.empty() ? params.lower[i] : params.init_lower[i];
}

double init_upper(const Params& params, int d) {
  const auto i = static_cast<std::size_t>(d);
  return params.init_upper.empty() ? params.upper[i] : params.init_upper[i];
}

bool in_search_range(const Params& params, std::span<const double> x) {
  for (std::size_t d = 0; d < x.size(); ++d)
    if (!(x[d] >= params.lower[d] && x[d] <= params.upper[d])) return false;
  return true;
}

double vmax(const Params& params, int d) {
  const auto i = static_cast<std::size_t>(d);
  return params.vmax_fraction * (params.upper[i] - params.lower[i]);
}

bool is_generational(Algorithm algorithm) { return algorithm != Algorithm::clpso && algorithm != Algorithm::pso; }

std::string_view to_string(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::clpso: return "clpso";
    case Algorithm::pso: return "pso";
    case Algorithm::cmaes: return "cmaes";
    case Algorithm::xnes: return "xnes";
    case Algorithm::sade: return "sade";
    case Algorithm::pso_gen: return "pso_gen";
  }
  return "clpso";
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (auto a : kAlgorithms) names.emplace_back(to_string(a));
  return names;
}

std::string_view to_string(Variant variant) { return variant == Variant::paper ? "paper" : "code"; }

Algorithm parse_algorithm(std::string_view name) {
  std::string known;
  for (auto a : kAlgorithms) {
    if (name == to_string(a)) return a;
    if (!known.empty()) known += ", ";
    known += to_string(a);
  }
  throw std::invalid_argument("algorithm '" + std::string(name) + "' is not one of " + known);
}

Variant parse_variant(std::string_view name) {
  if (name == "paper") return Variant::paper;
  if (name == "code") return Variant::code;
  throw std::invalid_argument("variant '" + std::string(name) + "' is not one of paper, code");
}

std::string_view to_string(Boundary boundary) { return boundary == Boundary::clamp ? "clamp" : "skip"; }

Boundary parse_boundary(std::string_view name) {
  if (name == "skip") return Boundary::skip;
  if (name == "clamp") return Boundary::clamp;
  throw std::invalid_argument("boundary '" + std::string(name) + "' is not one of skip, clamp");
}

}  // namespace gs::swarm
