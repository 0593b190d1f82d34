// Parameters of the swarm core: CLPSO (Liang, Qin, Suganthan, Baskar, "Comprehensive learning
// particle swarm optimizer for global optimization of multimodal functions", IEEE TEC 10(3):
// 281-295, 2006), the plain global-best PSO baseline, and the PCLPSO multi-swarm exchange of
// the gait paper (Algorithms 1-3). A Params value is plain data; validate() checks it and every
// component that takes one calls validate() first.
//
// Fitness convention: the core minimises. The walk fitness F of the gait paper (Eq. 23) is
// maximised, so the walk client passes -F to the core.
//
// NOTE: this header and params.cpp are their own library (gs::swarm_params, the standard library
// only) on the lowest floor: the cluster's params message (proto/cluster_messages.hpp) carries a
// Params as it is, so the distributed run and the in-process runner share one struct, one set of
// defaults and one validator.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gs::swarm {

/// The update rule a particle follows, or the population-based algorithm of pagmo2 a swarm runs.
/// CLPSO and PSO are particles (each client moves its own, Particle); the others are
/// generational: the swarm's algorithm asks for a whole generation, the clients evaluate it,
/// the algorithm is told the values (common/swarm/generational.hpp, one generation per round).
enum class Algorithm {
  clpso,    ///< comprehensive learning PSO (exemplars per dimension), optional gbest term c2
  pso,      ///< plain global-best PSO with inertia: own pbest (c1) and the swarm's best (c2)
  cmaes,    ///< pagmo2's CMA-ES (Hansen's covariance matrix adaptation evolution strategy)
  xnes,     ///< pagmo2's xNES (exponential natural evolution strategies, Glasmachers et al. 2010)
  sade,     ///< pagmo2's SaDE (self-adaptive differential evolution, jDE adaptation)
  pso_gen,  ///< pagmo2's generational PSO (every particle moves, then all are evaluated)
};

/// Which formula gives the learning probability Pc_i of particle i = 1..ps.
enum class PcFormula {
  paper,  ///< Eq. (10): Pc_i = 0.05 + 0.45 (exp(10 (i-1)/(ps-1)) - 1) / (exp(10) - 1)
  code,   ///< released code: Pc_i = 0.5 (exp(t_i) - 1) / (exp(5) - 1), t_i = 5 (i-1)/(ps-1)
};

/// What a particle does when its move takes a coordinate outside the search range.
enum class Boundary {
  skip,   ///< CLPSO's rule: the position is not evaluated (its pbest stays) until it is back in range
  clamp,  ///< absorbing wall: the coordinate is put on the bound it crossed, its velocity set to 0,
          ///< and the position is evaluated (no client idles a round out of range)
};

/// A bundle of the settings on which the CLPSO paper text and the authors' released code differ.
/// NOTE: measured over 30 seeds at 30-D, 200 000 evaluations (gs-table-clpso), the code variant
/// reproduces Table IV on Rastrigin (1.7e-10 vs 4.85e-10), noncontinuous Rastrigin and Schwefel
/// and goes further than published on Sphere, Griewank and Weierstrass; the paper variant is at
/// the published order on Sphere but 4-5 orders worse on both Rastrigins. The code variant is
/// therefore the default everywhere (Params, gaitswarm-master --in-process, run configs).
enum class Variant {
  paper,  ///< Pc from Eq. (10), m = 7 reset on improvement, w: 0.9 -> 0.4, tournament of others
  code,   ///< Pc from the code, m = 5 never reset, w: 0.9 -> 0.2, tournament may draw itself
};

/// Every setting of a run. Defaults are those of CLPSO as the authors' released code has them
/// (Variant::code, which reproduces Table IV; with_variant(params, Variant::paper) gives the
/// paper text's), one swarm of 40 particles; the bounds must be filled in (see apply_ranges in
/// benchmarks.hpp).
struct Params {
  Algorithm algorithm = Algorithm::clpso;
  /// The settings of a generational algorithm (pagmo2's own names, e.g. {"sigma0": 0.3}) as the
  /// text of one JSON object; "{}" for their defaults. CLPSO and PSO take none (their settings
  /// are the fields below). Checked by check_generational_settings (generational.hpp).
  std::string algorithm_config = "{}";
  int swarms = 1;             ///< n, number of slave swarms (1: no master exchange at all)
  int particles = 40;         ///< k, particles per swarm (ps in the CLPSO paper), >= 2
  int migration_period = 10;  ///< P, rounds between exchanges with the master (Algorithm 2)
  int refresh_gap = 5;        ///< m, non-improving rounds before a particle redraws exemplars
  /// Whether an improvement of pbest resets the refresh counter (paper: yes; code: no).
  bool reset_on_improvement = false;
  double w0 = 0.9;            ///< inertia weight at the first move
  double w1 = 0.2;            ///< inertia weight at the end of the inertia horizon (paper: 0.4)
  double c1 = 1.49445;        ///< c: coefficient of the exemplar term (CLPSO) or of pbest (PSO)
  double c2 = 0.0;            ///< coefficient of the term toward the LocalPool's best (0: off)
  double vmax_fraction = 0.2; ///< |V_d| <= vmax_fraction * (upper_d - lower_d)
  /// Out-of-range moves of CLPSO and PSO particles (generational algorithms keep pagmo2's own
  /// bounds handling). NOTE: with skip, a walk search of 16 parameters at w ~ 0.9 left 53 % of
  /// its positions unevaluated and their clients idle (results/transfer/search, docs/transfer.md).
  Boundary boundary = Boundary::skip;
  PcFormula pc_formula = PcFormula::code;
  /// Whether the tournament draws its two particles among the others only (paper text: yes;
  /// released code: no, either may be the particle itself, and the dimension forced to learn
  /// when none did takes a tournament winner instead of a random other particle).
  bool tournament_excludes_self = false;
  /// Whether the particle whose LocalPool entry was replaced by the migrating gBest adopts it
  /// as its own pbest (true), or the replacement lives in the pool for one round only (false).
  bool adopt_migrant = true;
  std::vector<double> lower;       ///< search range, lower bound per dimension
  std::vector<double> upper;       ///< search range, upper bound per dimension
  std::vector<double> init_lower;  ///< initialisation range (empty: the search range)
  std::vector<double> init_upper;  ///< initialisation range (empty: the search range)
  /// When set (one value per dimension, inside the search range): particle 0 of swarm 0 starts
  /// there instead of at its drawn point (its velocity is drawn as without it, the other particles
  /// are as without it): a search that refines around an earlier best keeps that best among its
  /// particles (scripts/run.sh's refine stage, scripts/lib/refine.py).
  std::vector<double> start_position;
  std::vector<std::string> names;  ///< dimension names (empty, or one per dimension)
  std::uint64_t seed = 1;          ///< the run seed; every random stream derives from it
  std::int64_t max_iterations = 0;   ///< stop after this many moves (0: no limit)
  std::int64_t max_evaluations = 0;  ///< stop once this many fitness values were computed (0: none)
  /// Stop once the best fitness is <= target_fitness (-inf: never).
  double target_fitness = -std::numeric_limits<double>::infinity();

  /// The number of dimensions, lower.size().
  [[nodiscard]] int dimension() const { return static_cast<int>(lower.size()); }
  bool operator==(const Params&) const = default;
};

/// Throws std::invalid_argument when a value of `params` is out of range; the message names the
/// field, the value received and the allowed range, e.g. "swarm params: particles = 1 is out of
/// range (allowed: 2 to 100000)".
void validate(const Params& params);

/// Returns `params` with the settings of `variant` (Pc formula, m, its reset rule, w1, the
/// tournament's rule) applied.
[[nodiscard]] Params with_variant(Params params, Variant variant);

/// The defaults of `algorithm`: CLPSO as above (the code variant); PSO as the CLPSO paper's
/// PSO-w, w 0.9 -> 0.4 and c1 = c2 = 1.49445 (with_variant then sets w1 as for CLPSO).
[[nodiscard]] Params default_params(Algorithm algorithm);

/// The learning probability Pc_i of the particle with zero-based index `index` in a swarm of
/// `particles` (>= 2) particles, i = index + 1 in the paper's numbering.
[[nodiscard]] double learning_probability(PcFormula formula, int index, int particles);

/// The number of moves over which the inertia falls from w0 to w1: max_iterations when set,
/// else max_evaluations / (swarms * particles) (at least 1), the smaller when both are set.
[[nodiscard]] std::int64_t inertia_horizon(const Params& params);

/// The inertia weight of move `iteration` (1 = the first move after the initial evaluation):
/// w = w0 - (w0 - w1) * min(iteration, G) / G with G = inertia_horizon(params).
[[nodiscard]] double inertia(const Params& params, std::int64_t iteration);

/// The lower initialisation bound of dimension `d` (init_lower, or lower when that is empty).
[[nodiscard]] double init_lower(const Params& params, int d);
/// The upper initialisation bound of dimension `d` (init_upper, or upper when that is empty).
[[nodiscard]] double init_upper(const Params& params, int d);
/// Whether every coordinate of `x` lies in the search range of `params` (lower_d <= x_d <=
/// upper_d): only such a position is evaluated (CLPSO's rule, kept for every algorithm).
[[nodiscard]] bool in_search_range(const Params& params, std::span<const double> x);
/// The velocity bound Vmax of dimension `d`: vmax_fraction * (upper[d] - lower[d]).
[[nodiscard]] double vmax(const Params& params, int d);

/// Whether `algorithm` is generational (one of pagmo2's: asked for a generation per round)
/// rather than a particle update (CLPSO, PSO).
[[nodiscard]] bool is_generational(Algorithm algorithm);

/// The name of `algorithm` ("clpso", "pso", "cmaes", "xnes", "sade", "pso_gen").
[[nodiscard]] std::string_view to_string(Algorithm algorithm);
/// Every algorithm's name, in the order of the enum.
[[nodiscard]] std::vector<std::string> algorithm_names();
/// The name of `variant` ("paper", "code").
[[nodiscard]] std::string_view to_string(Variant variant);
/// Parses an algorithm's name (see algorithm_names); throws std::invalid_argument naming the
/// value and the known names otherwise.
[[nodiscard]] Algorithm parse_algorithm(std::string_view name);
/// Parses "paper" or "code"; throws std::invalid_argument naming the value otherwise.
[[nodiscard]] Variant parse_variant(std::string_view name);
/// The name of `boundary` ("skip", "clamp").
[[nodiscard]] std::string_view to_string(Boundary boundary);
/// Parses "skip" or "clamp"; throws std::invalid_argument naming the value otherwise.
[[nodiscard]] Boundary parse_boundary(std::string_view name);

}  // namespace gs::swarm
