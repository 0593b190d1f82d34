#include "common/swarm/generation_runner.hpp"

#include "common/swarm/exchange.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace gs::swarm {

GenerationRunner::GenerationRunner(Params params, BatchEvaluator evaluator)
    : params_(std::move(params)), evaluator_(std::move(evaluator)) {
  validate(params_);
  if (!is_generational(params_.algorithm))
    throw std::invalid_argument("GenerationRunner: " + std::string(to_string(params_.algorithm)) +
                                " is not generational (Runner runs it)");
  if (!evaluator_) throw std::invalid_argument("GenerationRunner: the evaluator is empty");
  swarms_.reserve(static_cast<std::size_t>(params_.swarms));
  for (int s = 0; s < params_.swarms; ++s) swarms_.emplace_back(params_, s);
}

void GenerationRunner::advance() {
  if (done()) throw std::logic_error("GenerationRunner::advance: the run is done");
  const std::int64_t t = iteration_ + 1;

  // every swarm's positions; one batch of those inside the search range
  std::vector<std::vector<double>> batch;
  for (auto& swarm : swarms_)
    for (const auto& x : swarm.ask()) {
      if (in_search_range(params_, x)) batch.push_back(x);
      else ++out_of_range_;
    }
  std::vector<double> values;
  if (!batch.empty()) values = evaluator_(batch);
  if (values.size() != batch.size())
    throw std::runtime_error("GenerationRunner: the evaluator returned " + std::to_string(values.size()) +
                             " values for " + std::to_string(batch.size()) + " positions");
  evaluations_ += static_cast<std::int64_t>(batch.size());

  // the values back to their swarms, in the same order
  std::size_t next = 0;
  for (auto& swarm : swarms_) {
    const auto& asked = swarm.ask();
    std::vector<std::optional<double>> told(asked.size());
    for (std::size_t i = 0; i < asked.size(); ++i)
      if (in_search_range(params_, asked[i])) told[i] = values[next++];
    swarm.tell(told);
  }

  // the exchange after round t: gBest, the best of the swarms' bests, offered to every swarm
  progress_ = Progress{};
  if (is_migration_round(params_, t + 1)) {
    std::vector<PoolEntry> elite;
    for (const auto& swarm : swarms_) elite.push_back(swarm.best());
    const PoolEntry gbest = elite[best_index(elite)];
    for (auto& swarm : swarms_) (void)swarm.accept_migrant(gbest);
    progress_.migrated = true;
    progress_.gbest_fitness = gbest.fitness;
    ++migrations_;
  }

  // the best over all swarms
  for (const auto& swarm : swarms_) offer_best(swarm.best());
  close_round(params_, t);
}

RunResult GenerationRunner::run(const std::function<void(const Progress&)>& on_round) {
  return run_rounds([this] { advance(); }, on_round);
}

RunResult run_swarms(const Params& params, BatchEvaluator evaluator,
                     const std::function<void(const Progress&)>& on_round) {
  if (is_generational(params.algorithm)) return GenerationRunner(params, std::move(evaluator)).run(on_round);
  return Runner(params, std::move(evaluator)).run(on_round);
}

}  // namespace gs::swarm
