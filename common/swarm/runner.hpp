// The in-process runner: n swarms of k particles driven in one process, with the master/swap
// exchange of PCLPSO (exchange.hpp) done in memory and every fitness value asked of a batch
// evaluator. It is the reference the distributed master, swap and clients reproduce bit for bit.
//
// One round:
//   round 0: every particle is evaluated at its initial position;
//   round t >= 1: every particle steps (Particle::step with its swarm's LocalPool and t), then
//     the particles inside the search range are evaluated in one batch (swarm by swarm, particle
//     by particle) and the others are not;
//   then every particle records its value, each swarm's LocalPool becomes its particles' pbests,
//   and after round t the exchange runs when is_migration_round(params, t + 1).
// The stop criterion is checked after every round (stop_reason); so the last round may take the
// evaluation count past max_evaluations by less than n * k.
// NOTE: a distributed run stops at the same round as this runner only if it checks the same
// criterion on the same numbers after every round: the evaluation count summed over all swarms
// and the best pbest over all swarms. max_iterations needs no such sum.
#pragma once

#include "common/swarm/params.hpp"
#include "common/swarm/particle.hpp"
#include "common/swarm/rng.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

namespace gs::swarm {

/// Computes the (minimised) fitness of every position of a batch, in order. The runner calls it
/// once per round with the positions to evaluate; it must return exactly one value per position.
using BatchEvaluator = std::function<std::vector<double>(const std::vector<std::vector<double>>&)>;

/// The fitness of one position (minimised).
using Objective = std::function<double(std::span<const double>)>;

/// A batch evaluator that calls `objective` on each position in turn, in this thread.
[[nodiscard]] BatchEvaluator serial_evaluator(Objective objective);

/// Why a run stopped.
enum class StopReason { none, target, evaluations, iterations };

/// The name of `reason` ("none", "target", "evaluations", "iterations").
[[nodiscard]] std::string_view to_string(StopReason reason);

/// The stop criterion, checked after each round: `best` <= target_fitness, else `evaluations`
/// >= max_evaluations (when set), else `iterations` (moves done) >= max_iterations (when set).
[[nodiscard]] StopReason stop_reason(const Params& params, std::int64_t iterations,
                                     std::int64_t evaluations, double best);

/// What the runner reports after each round.
struct Progress {
  std::int64_t iteration = 0;    ///< the round just done (0 = initial evaluation)
  std::int64_t evaluations = 0;  ///< fitness values computed so far, all swarms
  std::int64_t out_of_range = 0; ///< positions so far not evaluated (outside the search range)
  double best_fitness = 0.0;     ///< the best pbest over all swarms
  bool migrated = false;         ///< whether the exchange ran after this round
  double gbest_fitness = 0.0;    ///< the migrating gBest's fitness (when migrated)
};

/// The outcome of a run.
struct RunResult {
  PoolEntry best;                 ///< the best pbest found, over all swarms
  std::int64_t iterations = 0;    ///< moves done (the last round's number)
  std::int64_t evaluations = 0;   ///< fitness values computed
  std::int64_t migrations = 0;    ///< exchanges with the master
  StopReason stop = StopReason::none;
  /// Positions not evaluated because they lay outside the search range; evaluations +
  /// out_of_range = (iterations + 1) * swarms * particles.
  std::int64_t out_of_range = 0;
};

/// What every in-process runner keeps from round to round: the counts, the best so far, the
/// last round's progress and the stop criterion (Runner here, GenerationRunner for pagmo's
/// algorithms).
class RunTally {
 public:
  /// Whether the stop criterion held after the last round.
  [[nodiscard]] bool done() const { return stop_ != StopReason::none; }
  /// The last round done (-1 before the first).
  [[nodiscard]] std::int64_t iteration() const { return iteration_; }
  /// Fitness values computed so far.
  [[nodiscard]] std::int64_t evaluations() const { return evaluations_; }
  /// Positions so far not evaluated because they lay outside the search range.
  [[nodiscard]] std::int64_t out_of_range() const { return out_of_range_; }
  /// Exchanges done so far.
  [[nodiscard]] std::int64_t migrations() const { return migrations_; }
  /// The best so far over all swarms (fitness +inf before the first round).
  [[nodiscard]] const PoolEntry& best() const { return best_; }
  /// The progress record of the last round.
  [[nodiscard]] const Progress& progress() const { return progress_; }
  /// The result so far.
  [[nodiscard]] RunResult result() const;

 protected:
  /// `candidate` becomes the best so far when it is better (or the first).
  void offer_best(const PoolEntry& candidate);
  /// Ends round `t`: the progress record gets the counts and the best, and the stop criterion
  /// of `params` is checked.
  void close_round(const Params& params, std::int64_t t);
  /// Calls `advance` until the stop criterion holds, and `on_round` (when set) after each round.
  RunResult run_rounds(const std::function<void()>& advance, const std::function<void(const Progress&)>& on_round);

  std::int64_t iteration_ = -1;
  std::int64_t evaluations_ = 0;
  std::int64_t out_of_range_ = 0;
  std::int64_t migrations_ = 0;
  PoolEntry best_;
  Progress progress_;
  StopReason stop_ = StopReason::none;
};

/// Drives params.swarms swarms of params.particles particles in memory.
class Runner : public RunTally {
 public:
  /// Validates `params` (throws std::invalid_argument as validate() does, or for a generational
  /// algorithm, which GenerationRunner runs) and builds every
  /// particle (Particle(params, {s, j})) and every swap stream (swap_rng(seed, s)); evaluates
  /// nothing yet.
  Runner(Params params, BatchEvaluator evaluator);

  /// Runs the next round (see the file comment). Throws std::logic_error when the run is done
  /// and std::runtime_error when the evaluator returns the wrong number of values.
  void advance();

  /// Runs rounds until the stop criterion holds, calling `on_round` (when set) after each one.
  RunResult run(const std::function<void(const Progress&)>& on_round = {});

  /// The validated parameters.
  [[nodiscard]] const Params& params() const { return params_; }
  /// The LocalPool of every swarm as the clients last received it (after any exchange).
  [[nodiscard]] const std::vector<LocalPool>& pools() const { return pools_; }
  /// The particles of swarm `s`.
  [[nodiscard]] const std::vector<Particle>& particles(int s) const;

 private:
  Params params_;
  BatchEvaluator evaluator_;
  std::vector<std::vector<Particle>> swarms_;
  std::vector<LocalPool> pools_;
  std::vector<Rng> swaps_;
  std::vector<std::vector<double>> batch_;
};

}  // namespace gs::swarm
