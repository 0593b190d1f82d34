// One swarm of a population-based algorithm of pagmo2 (Biscani and Izzo, "A parallel global
// multiobjective framework for optimization: pagmo", JOSS 5(53), 2020; Debian's libpagmo-dev
// 2.18): CMA-ES, xNES, SaDE or generational PSO, driven one generation per round by ask and tell,
// so that a swap can hand the generation's positions to its clients as it hands particles now.
//
// Round 0 asks for the initial population: the initial positions of the CLPSO particles of the
// same run (Particle(params, {swarm, j}).position(), drawn in the initialisation range), so every
// algorithm starts a seed from the same points. Round r >= 1 asks for generation r.
//
// NOTE (the ask/tell gap): a pagmo algorithm evolves a population in one call, evaluating the new
// individuals inside it through the population's problem. The swarm's problem here is a tape
// (detail::ReplayProblem in the .cpp), not the objective. ask() evolves a *copy* of the algorithm
// and population for one generation with the tape recording: every fitness call records the
// position and returns a placeholder, and the copy is thrown away. tell() evolves the real
// algorithm and population for one generation with the tape replaying: the k-th fitness call must
// ask for exactly the k-th recorded position (same bits; else std::logic_error) and gets the
// clients' value. This is exact because the four algorithms draw a whole generation before any of
// its values can change what they draw next (CMA-ES and xNES sample from the distribution of the
// generation's start; SaDE builds every trial from the generation's start population and, with
// jDE adaptation, only individual i's own F and CR; generational PSO moves every particle before
// evaluating any), and the algorithm's random engine is part of the copied state. SaDE's iDE
// adaptation (variant_adptv 2) reads other individuals' F and CR updated within the generation:
// it is refused. A batch evaluator (pagmo's bfe) would invert the control instead (pagmo calls us
// in the middle of evolve), so no checkpoint could be taken between rounds; the copy costs one
// more pass of the algorithm's own arithmetic per generation, nothing of the objective.
//
// NOTE (bit for bit): tell() leaves the algorithm and population exactly where pagmo2's own
// evolve of one generation (gen = 1, memory = true) leaves them on the same objective, so a run
// of G rounds equals G calls of pagmo's evolve with gen = 1 bit for bit (tested). It equals one
// call with gen = G for SaDE (up to ties), and for CMA-ES and xNES when k * dimension is even:
// each call makes a new std::normal_distribution, which drops the cached second value of a pair
// when a generation draws an odd number of normals. Generational PSO re-reads its particles'
// positions from the population (their memories) at every call, so G calls of one generation are
// not one call of G generations (pagmo's own island behaviour at gen = 1).
//
// Positions outside the search range (CMA-ES or xNES with force_bounds false) are not evaluated,
// as CLPSO does not evaluate them: the caller tells std::nullopt and the algorithm gets +inf.
//
// Migration (best-individual): accept_migrant puts the migrant in place of the worst individual
// when it is better (SaDE: that individual; generational PSO: that particle's memory, where its
// next move starts). CMA-ES and xNES keep it out: with memory they draw every generation from
// their own mean and covariance, which the population does not feed back, so a migrant would be
// overwritten unseen; their swarms only report their best.
#pragma once

#include "common/swarm/params.hpp"
#include "common/swarm/particle.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gs::swarm {

/// Checks the generational settings of `params` (algorithm_config against the algorithm's
/// settings, the population size against the algorithm's minimum). Throws std::invalid_argument
/// naming the key, e.g. "algorithm_config.sigma0 = 2 is out of range (allowed: greater than 0
/// and at most 1)", "algorithm_config.gen: ..." for a setting the round-by-round drive sets
/// itself, or "particles = 4 is below cmaes's minimum population of 5". Does nothing for CLPSO
/// and PSO, except that their algorithm_config must be "{}".
void check_generational_settings(const Params& params);

/// The settings of `params`'s generational algorithm with every default filled in, as the text
/// of one JSON object (pagmo's names and our defaults; see docs/optimizers.md). Throws as
/// check_generational_settings does.
[[nodiscard]] std::string resolved_settings(const Params& params);

/// The seed of the pagmo algorithm of swarm `swarm` in the run seeded with `seed` (pagmo seeds
/// are 32 bits): the high half of the first output of Rng(swap_key(seed, swarm) ^ a constant).
[[nodiscard]] unsigned pagmo_seed(std::uint64_t seed, int swarm);

/// pagmo2's own run of swarm 0 of `params` (its algorithm with the resolved settings and seed,
/// from the same initial population), with `objective` evaluated inside pagmo's evolve as pagmo
/// does (no ask and tell): `calls` evolve calls of `generations` generations each. Returns the
/// champion (the best individual it ever held) and counts its evaluations in `evaluations`
/// when given. The reference the ask-and-tell drive is tested against, and, with one call of
/// every generation, the table's "pagmo's own" column for generational PSO.
[[nodiscard]] PoolEntry pagmo_reference(const Params& params, const std::function<double(std::span<const double>)>& objective,
                                        unsigned calls, unsigned generations);

/// One swarm of a generational algorithm (see the file comment).
class Generational {
 public:
  /// Builds the algorithm of swarm `swarm` from `params` (check_generational_settings first;
  /// throws std::invalid_argument as it does, or for a non-generational algorithm). Nothing is
  /// asked yet.
  Generational(const Params& params, int swarm);
  /// Continues a swarm from `state` (save()'s text). Throws std::invalid_argument when the state
  /// does not parse or belongs to another algorithm, dimension or population size.
  Generational(const Params& params, int swarm, const std::string& state);
  Generational(const Generational&) = delete;
  Generational& operator=(const Generational&) = delete;
  Generational(Generational&&) noexcept;
  Generational& operator=(Generational&&) noexcept;
  ~Generational();

  /// The positions of the next round (params.particles of them, each params.dimension()
  /// coordinates), in order; the same ones again until tell(). Round 0: the initial population.
  const std::vector<std::vector<double>>& ask();

  /// Tells the fitness (minimised) of every position ask() gave, in its order: std::nullopt
  /// for one not evaluated (outside the search range, or lost); NaN or an infinity counts as not
  /// evaluated (pagmo is told the largest finite double for those, Boost cannot archive +inf). Advances
  /// the round. Throws std::invalid_argument for a wrong count, std::logic_error when nothing
  /// was asked or the algorithm asked other positions than it did in ask().
  void tell(std::span<const std::optional<double>> values);

  /// Best-individual migration (see the file comment): whether `migrant` took the place of the
  /// worst individual. A migrant that is no better than the worst, or is this swarm's own best,
  /// is not taken; CMA-ES and xNES never take one.
  bool accept_migrant(const PoolEntry& migrant);

  /// The best position told so far and its fitness (+inf and the first initial position before
  /// round 0 was told).
  [[nodiscard]] const PoolEntry& best() const;
  /// The round the next ask() is for (0: the initial population).
  [[nodiscard]] std::int64_t round() const;

  /// The whole state between two rounds (after a tell, or before round 0), as text: the pagmo
  /// algorithm and population in a Boost text archive (pagmo's own serialization) inside a JSON
  /// object with the round and the best so far. Throws std::logic_error between ask and tell.
  [[nodiscard]] std::string save() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gs::swarm
