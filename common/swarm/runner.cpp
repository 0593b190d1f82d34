#include "common/swarm/runner.hpp"

#include "common/swarm/exchange.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace gs::swarm {

BatchEvaluator serial_evaluator(Objective objective) {
  return [objective = std::move(objective)](const std::vector<std::vector<double>>& positions) {
    std::vector<double> values;
    values.reserve(positions.size());
    for (const auto& x : positions) values.push_back(objective(x));
    return values;
  };
}

std::string_view to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "none";
    case StopReason::target: return "target";
    case StopReason::evaluations: return "evaluations";
    case StopReason::iterations: return "iterations";
  }
  return "none";
}

StopReason stop_reason(const Params& params, std::int64_t iterations, std::int64_t evaluations,
                       double best) {
  if (best <= params.target_fitness) return StopReason::target;
  if (params.max_evaluations > 0 && evaluations >= params.max_evaluations)
    return StopReason::evaluations;
  if (params.max_iterations > 0 && iterations >= params.max_iterations)
    return StopReason::iterations;
  return StopReason::none;
}

Runner::Runner(Params params, BatchEvaluator evaluator)
    : params_(std::move(params)), evaluator_(std::move(evaluator)) {
  validate(params_);
  if (is_generational(params_.algorithm))
    throw std::invalid_argument("Runner: " + std::string(to_string(params_.algorithm)) +
                                " is generational (GenerationRunner runs it)");
  if (!evaluator_) throw std::invalid_argument("Runner: the evaluator is empty");
  // particles, their LocalPools and the swap streams
  const auto n = static_cast<std::size_t>(params_.swarms);
  swarms_.resize(n);
  pools_.resize(n);
  for (int s = 0; s < params_.swarms; ++s) {
    auto& swarm = swarms_[static_cast<std::size_t>(s)];
    swarm.reserve(static_cast<std::size_t>(params_.particles));
    for (int j = 0; j < params_.particles; ++j) swarm.emplace_back(params_, ParticleId{s, j});
    swaps_.push_back(swap_rng(params_.seed, s));
  }
}

void Runner::advance() {
  if (done()) throw std::logic_error("Runner::advance: the run is done");
  const std::int64_t t = iteration_ + 1;

  // move every particle (not in the initial round)
  if (t > 0)
    for (std::size_t s = 0; s < swarms_.size(); ++s)
      for (auto& p : swarms_[s]) p.step(params_, pools_[s], t);

  // one batch of the particles inside the search range; the others are counted, not evaluated
  batch_.clear();
  for (const auto& swarm : swarms_)
    for (const auto& p : swarm) {
      if (p.in_range(params_)) batch_.emplace_back(p.position().begin(), p.position().end());
      else ++out_of_range_;
    }
  std::vector<double> values;
  if (!batch_.empty()) values = evaluator_(batch_);
  if (values.size() != batch_.size())
    throw std::runtime_error("Runner: the evaluator returned " + std::to_string(values.size()) +
                             " values for " + std::to_string(batch_.size()) + " positions");
  evaluations_ += static_cast<std::int64_t>(batch_.size());

  // record the values in the same order, and rebuild the LocalPools
  std::size_t next = 0;
  for (std::size_t s = 0; s < swarms_.size(); ++s) {
    auto& pool = pools_[s];
    pool.resize(swarms_[s].size());
    for (std::size_t j = 0; j < swarms_[s].size(); ++j) {
      auto& p = swarms_[s][j];
      const std::optional<double> value =
          p.in_range(params_) ? std::optional<double>(values[next++]) : std::nullopt;
      p.record(params_, value);
      pool[j] = p.pbest();
    }
  }

  // the master/swap exchange, after round t (d = t + 1 in Algorithm 2)
  progress_ = Progress{};
  if (is_migration_round(params_, t + 1)) {
    progress_.migrated = true;
    progress_.gbest_fitness = exchange(pools_, swaps_).fitness;
    ++migrations_;
  }

  // the best pbest over all swarms
  for (const auto& pool : pools_) offer_best(pool[best_index(pool)]);
  close_round(params_, t);
}

RunResult Runner::run(const std::function<void(const Progress&)>& on_round) {
  return run_rounds([this] { advance(); }, on_round);
}

const std::vector<Particle>& Runner::particles(int s) const {
  return swarms_.at(static_cast<std::size_t>(s));
}

void RunTally::offer_best(const PoolEntry& candidate) {
  if (candidate.fitness < best_.fitness || best_.position.empty()) best_ = candidate;
}

void RunTally::close_round(const Params& params, std::int64_t t) {
  iteration_ = t;
  progress_.iteration = t;
  progress_.evaluations = evaluations_;
  progress_.out_of_range = out_of_range_;
  progress_.best_fitness = best_.fitness;
  stop_ = stop_reason(params, iteration_, evaluations_, best_.fitness);
}

RunResult RunTally::run_rounds(const std::function<void()>& advance,
                               const std::function<void(const Progress&)>& on_round) {
  while (!done()) {
    advance();
    if (on_round) on_round(progress_);
  }
  return result();
}

RunResult RunTally::result() const {
  return RunResult{best_, iteration_, evaluations_, migrations_, stop_, out_of_range_};
}

}  // namespace gs::swarm
