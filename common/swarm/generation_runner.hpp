// The in-process runner of the generational algorithms (generational.hpp): n swarms of one
// pagmo2 algorithm driven round by round in one process, every position asked of a batch
// evaluator, with the master/swap exchange done in memory. It is the reference the distributed
// master, swap and clients reproduce bit for bit, as runner.hpp is for CLPSO and PSO.
//
// One round t (t = 0: the initial population): every swarm is asked for its positions; those
// inside the search range are evaluated in one batch (swarm by swarm, position by position), the
// others are not; every swarm is told its values; then, when is_migration_round(params, t + 1),
// gBest (the best of the swarms' bests) goes to every swarm's accept_migrant (best-individual
// migration; CMA-ES and xNES take none). The stop criterion is runner.hpp's stop_reason, checked
// after every round.
#pragma once

#include "common/swarm/generational.hpp"
#include "common/swarm/runner.hpp"

#include <functional>
#include <vector>

namespace gs::swarm {

/// Drives params.swarms swarms of a generational algorithm in memory.
class GenerationRunner : public RunTally {
 public:
  /// Validates `params` (validate, check_generational_settings; throws std::invalid_argument as
  /// they do, or for CLPSO and PSO, which Runner runs) and builds every swarm; evaluates nothing yet.
  GenerationRunner(Params params, BatchEvaluator evaluator);

  /// Runs the next round (see the file comment). Throws std::logic_error when the run is done
  /// and std::runtime_error when the evaluator returns the wrong number of values.
  void advance();

  /// Runs rounds until the stop criterion holds, calling `on_round` (when set) after each one.
  RunResult run(const std::function<void(const Progress&)>& on_round = {});

  /// The swarm `s`.
  [[nodiscard]] Generational& swarm(int s) { return swarms_.at(static_cast<std::size_t>(s)); }

 private:
  Params params_;
  BatchEvaluator evaluator_;
  std::vector<Generational> swarms_;
};

/// Runs `params` to its end in memory with the runner its algorithm needs (Runner for CLPSO and
/// PSO, GenerationRunner for the others), calling `on_round` after every round.
RunResult run_swarms(const Params& params, BatchEvaluator evaluator,
                     const std::function<void(const Progress&)>& on_round = {});

}  // namespace gs::swarm
