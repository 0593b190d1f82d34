#include "common/swarm/exchange.hpp"

#include <stdexcept>
#include <string>

namespace gs::swarm {

bool is_migration_round(const Params& params, std::int64_t round) {
  return params.swarms > 1 && round > 0 && round % params.migration_period == 0;
}

std::size_t inject_migrant(std::vector<PoolEntry>& pool, const PoolEntry& gbest, Rng& swap) {
  if (pool.empty()) throw std::invalid_argument("inject_migrant: the pool is empty");
  const auto j = static_cast<std::size_t>(swap.below(pool.size()));
  pool[j] = gbest;
  return j;
}

PoolEntry choose_gbest(const std::vector<PoolEntry>& elite, const PoolEntry* best_so_far) {
  if (elite.empty()) throw std::invalid_argument("choose_gbest: an empty ElitePool");
  const PoolEntry& best = elite[best_index(elite)];
  if (best_so_far != nullptr && !best_so_far->position.empty() && best_so_far->fitness < best.fitness) return *best_so_far;
  return best;
}

PoolEntry exchange(std::vector<std::vector<PoolEntry>>& pools, std::vector<Rng>& swaps) {
  if (pools.size() != swaps.size())
    throw std::invalid_argument("exchange: " + std::to_string(pools.size()) + " pools but " +
                                std::to_string(swaps.size()) + " swap streams");
  // the ElitePool: every swarm's lBest, then its best
  std::vector<PoolEntry> elite;
  elite.reserve(pools.size());
  for (const auto& pool : pools) elite.push_back(pool[best_index(pool)]);
  PoolEntry gbest = choose_gbest(elite);

  // gBest back into a random entry of every LocalPool
  for (std::size_t s = 0; s < pools.size(); ++s) inject_migrant(pools[s], gbest, swaps[s]);
  return gbest;
}

}  // namespace gs::swarm
