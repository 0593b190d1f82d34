// One particle of a swarm, as the client of Algorithm 3 holds it: position, velocity, pbest,
// exemplars, refresh counter and its own random stream. The particle never sees a transport:
// it is told its fitness (record) and is given the LocalPool (step), and it works the same in
// the in-process runner and in a client process, bit for bit for the same seed.
//
// CLPSO update (Liang et al. 2006, Eq. (9)), for every dimension d:
//   V_d <- w V_d + c1 r1_d (pbest_{f(d)},d - X_d) [+ c2 r2_d (lbest_d - X_d)]
//   V_d <- clamp(V_d, -Vmax_d, Vmax_d),  X_d <- X_d + V_d
// where pbest_{f(d)} is the LocalPool entry of the exemplar f(d), lbest is the best entry of
// the LocalPool (after a migration possibly the gBest), and r1_d, r2_d are uniform on [0, 1).
// Exemplars: for every d, with probability Pc_i f(d) is the better of two other particles drawn
// at random (tournament), else f(d) = i; if every f(d) = i, one random dimension learns from a
// random other particle. (Params::tournament_excludes_self false, the released code: the two
// may include i, and the forced dimension takes a tournament winner.) They are redrawn when the
// refresh counter reaches m. All random numbers come from the particle's own stream.
//
// Plain PSO update (the gait paper's experiment-1 baseline), for every dimension d:
//   V_d <- w V_d + c1 r1_d (pbest_i,d - X_d) + c2 r2_d (lbest_d - X_d), clamped as above.
//
// A particle outside the search range is not evaluated: record(std::nullopt) leaves its pbest
// unchanged and counts as a round without improvement. Positions are not clamped, unless
// Params::boundary is clamp: then a coordinate that left the range is put on the bound it
// crossed and its velocity set to 0 (an absorbing wall), and every position is in range.
#pragma once

#include "common/swarm/params.hpp"
#include "common/swarm/rng.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace gs::swarm {

/// Which particle: swarm id 0..n-1 and index 0..k-1 inside the swarm (i = index + 1 in the
/// CLPSO paper's numbering, which sets Pc_i).
struct ParticleId {
  int swarm = 0;
  int index = 0;
};

/// One pbest as the swap program stores it: a position and its (minimised) fitness.
struct PoolEntry {
  std::vector<double> position;
  double fitness = std::numeric_limits<double>::infinity();
};

/// The LocalPool of Algorithms 2-3: the k pbests of one swarm, entry j for particle j.
using LocalPool = std::vector<PoolEntry>;

/// The index of the best (lowest fitness) entry of `pool`, the lowest index on ties; this finds
/// lBest in a LocalPool and gBest in the master's ElitePool (indexed by swarm id). Throws
/// std::invalid_argument when the pool is empty.
[[nodiscard]] std::size_t best_index(const std::vector<PoolEntry>& pool);

/// The state of one particle and its update.
class Particle {
 public:
  /// Draws the initial position uniformly in the initialisation range and the initial velocity
  /// uniformly in [-Vmax_d, Vmax_d), from particle_rng(params.seed, id.swarm, id.index).
  /// Throws std::invalid_argument when `params` fails validate() or `id` is outside the swarms.
  Particle(const Params& params, ParticleId id);

  /// Which particle this is.
  [[nodiscard]] ParticleId id() const { return id_; }
  /// The current position X.
  [[nodiscard]] std::span<const double> position() const { return position_; }
  /// The current velocity V.
  [[nodiscard]] std::span<const double> velocity() const { return velocity_; }
  /// The personal best so far (the initial position with fitness +inf before the first
  /// finite record()).
  [[nodiscard]] const PoolEntry& pbest() const { return pbest_; }
  /// The exemplar index f(d) of every dimension (empty until the first step of a CLPSO particle).
  [[nodiscard]] std::span<const int> exemplars() const { return exemplars_; }
  /// The refresh counter: rounds without improvement since the last exemplar draw (paper
  /// variant: since the last improvement or draw).
  [[nodiscard]] int stall() const { return stall_; }
  /// How many times the exemplars have been drawn.
  [[nodiscard]] std::int64_t exemplar_draws() const { return exemplar_draws_; }

  /// Whether every coordinate lies in [lower_d, upper_d]; only then is the position evaluated.
  [[nodiscard]] bool in_range(const Params& params) const;

  /// Records the fitness of the current position (minimised; NaN counts as +inf), or
  /// std::nullopt when it was not evaluated because it is out of range. When the value is
  /// strictly below pbest's, pbest becomes the current position and (if
  /// params.reset_on_improvement) the refresh counter is reset; otherwise the counter grows by
  /// one. Returns whether pbest improved.
  bool record(const Params& params, std::optional<double> fitness);

  /// One move of round `iteration` (1 = the first move after the initial evaluation), given the
  /// LocalPool of this particle's swarm (params.particles entries, each of params.dimension()
  /// coordinates). In order: if params.adopt_migrant and pool[index] is strictly better than
  /// pbest, pbest becomes pool[index] (the migrant gBest); CLPSO redraws its exemplars from the
  /// pool's fitness values when none are drawn yet or the counter has reached m (and resets
  /// the counter); then velocity and position are updated as stated above, with inertia(params,
  /// iteration). Throws std::invalid_argument when the pool has the wrong shape.
  void step(const Params& params, const LocalPool& pool, std::int64_t iteration);

  /// Continues a particle whose process was restarted in the middle of a run (the client of
  /// Algorithm 3 rejoining its swap): pbest becomes `pbest` (the pbest the swap holds for it),
  /// the position becomes pbest's position and the velocity zero; the random stream, the
  /// exemplars (none drawn: the next step draws them) and the refresh counter are left as they
  /// are. The run goes on from there but is no longer bit identical to an uninterrupted one.
  /// Throws std::invalid_argument when `pbest` has the wrong number of coordinates.
  void rejoin(const PoolEntry& pbest);

 private:
  void draw_exemplars(const Params& params, const LocalPool& pool);

  ParticleId id_;
  std::vector<double> position_;
  std::vector<double> velocity_;
  PoolEntry pbest_;
  std::vector<int> exemplars_;
  int stall_ = 0;
  std::int64_t exemplar_draws_ = 0;
  Rng rng_;
};

}  // namespace gs::swarm
