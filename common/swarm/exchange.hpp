// The PCLPSO exchange of the gait paper (Algorithm 1, master; Algorithm 2, swap program), as
// pure functions on LocalPools, so that the in-process runner and the distributed master and
// swap programs make the same decisions from the same seed.
//
// Rounds: the swap program counts the rounds whose pBests it has received, d = 1, 2, ...
// (d = 1 is the initial evaluation). When d mod P == 0 (and there is more than one swarm), each
// swarm's lBest (best entry of its LocalPool) goes to the master's ElitePool, the master takes
// the best of it, gBest, and every swarm replaces one entry of its LocalPool, drawn uniformly
// from its swap stream, with gBest before sending the pool to its clients.
//
// NOTE: "replace" is total: the drawn entry takes gBest's position and fitness, and the
// particle that owns it adopts gBest as its pbest on its next step (Params::adopt_migrant,
// default true), so the migrant stays in the pool in later rounds instead of being overwritten
// by the particle's own older pbest one round later. The adopting particle's refresh counter is
// not touched. With adopt_migrant false the replacement is seen by the clients for one round.
#pragma once

#include "common/swarm/params.hpp"
#include "common/swarm/particle.hpp"
#include "common/swarm/rng.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gs::swarm {

/// Whether the swap programs exchange with the master after receiving the pBests of round
/// `round` (d of Algorithm 2, 1 = the initial evaluation): params.swarms > 1 and
/// round % params.migration_period == 0.
[[nodiscard]] bool is_migration_round(const Params& params, std::int64_t round);

/// Replaces an entry of `pool` drawn uniformly with `swap` (the swap stream of the pool's
/// swarm, see swap_rng) by `gbest`, and returns its index (Algorithm 2, line 16).
std::size_t inject_migrant(std::vector<PoolEntry>& pool, const PoolEntry& gbest, Rng& swap);

/// gBest of a round (Algorithm 1, lines 11-13): the best entry of the ElitePool `elite` (the
/// swarms' lBests of the round; the lowest index on ties), or `best_so_far` when that is strictly
/// better (a distributed run's master keeps it when the swarm that held it was lost or is late).
/// Throws std::invalid_argument when `elite` is empty.
[[nodiscard]] PoolEntry choose_gbest(const std::vector<PoolEntry>& elite, const PoolEntry* best_so_far = nullptr);

/// One whole exchange over all swarms (Algorithm 1, lines 11-14, and Algorithm 2, lines
/// 13-16): collects every pool's lBest, finds gBest, and injects it into every pool, drawing
/// pool s's entry from `swaps[s]`. Returns gBest.
PoolEntry exchange(std::vector<std::vector<PoolEntry>>& pools, std::vector<Rng>& swaps);

}  // namespace gs::swarm
