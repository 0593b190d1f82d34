// Deterministic random streams for the swarm core. Every particle and every swap program owns
// its own stream, derived from (run seed, swarm id, particle id), so that a particle produces
// the same numbers whether it runs inside the in-process runner or as a separate client process.
#pragma once

#include <array>
#include <cstdint>

namespace gs::swarm {

/// A xoshiro256** generator (Blackman and Vigna, 2018) seeded through splitmix64. Its output
/// is fully specified here, so runs are bit identical across compilers and standard libraries
/// (std::uniform_real_distribution is not).
class Rng {
 public:
  /// Builds the generator whose whole state is expanded from the 64-bit `key` by splitmix64.
  explicit Rng(std::uint64_t key);

  /// The next 64 raw bits.
  [[nodiscard]] std::uint64_t next();

  /// A double uniform on [0, 1), with 53 random bits.
  [[nodiscard]] double uniform();

  /// A double uniform on [lo, hi) (lo + (hi - lo) * uniform()).
  [[nodiscard]] double uniform(double lo, double hi);

  /// An integer uniform on [0, n), without modulo bias. `n` must be positive.
  [[nodiscard]] std::uint64_t below(std::uint64_t n);

 private:
  std::array<std::uint64_t, 4> state_{};
};

/// The key of particle `index` of swarm `swarm` in the run seeded with `seed`.
[[nodiscard]] std::uint64_t particle_key(std::uint64_t seed, int swarm, int index);

/// The key of the swap program (Algorithm 2) of swarm `swarm`; it chooses which LocalPool
/// entry the migrating gBest replaces.
[[nodiscard]] std::uint64_t swap_key(std::uint64_t seed, int swarm);

/// The stream of particle `index` of swarm `swarm`: Rng(particle_key(seed, swarm, index)).
[[nodiscard]] Rng particle_rng(std::uint64_t seed, int swarm, int index);

/// The stream of the swap program of swarm `swarm`: Rng(swap_key(seed, swarm)).
[[nodiscard]] Rng swap_rng(std::uint64_t seed, int swarm);

}  // namespace gs::swarm
