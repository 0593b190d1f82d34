#include "common/swarm/rng.hpp"

#include <limits>
#include <stdexcept>

namespace gs::swarm {
namespace {

// splitmix64 (Steele, Lea, Flood 2014): advances `state` and returns one well-mixed word
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

constexpr std::uint64_t rotl(std::uint64_t x, unsigned k) { return (x << k) | (x >> (64U - k)); }

// folds one more word into a running key
std::uint64_t fold(std::uint64_t key, std::uint64_t word) {
  std::uint64_t s = key ^ splitmix64(word);
  return splitmix64(s);
}

// NOTE: the tags keep particle and swap streams apart even for equal (swarm, index) numbers.
constexpr std::uint64_t particle_tag = 0x7061727469636c65ULL;  // "particle"
constexpr std::uint64_t swap_tag = 0x0000000073776170ULL;      // "swap"

}  // namespace

Rng::Rng(std::uint64_t key) {
  for (auto& word : state_) word = splitmix64(key);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(state_[1] * 5U, 7U) * 9U;
  const std::uint64_t t = state_[1] << 17U;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45U);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

std::uint64_t Rng::below(std::uint64_t n) {
  if (n == 0) throw std::invalid_argument("Rng::below: n must be positive");
  // reject the top partial block so that every residue is equally likely
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x = next();
  while (x >= limit) x = next();
  return x % n;
}

std::uint64_t particle_key(std::uint64_t seed, int swarm, int index) {
  return fold(fold(fold(seed, particle_tag), static_cast<std::uint64_t>(swarm)),
              static_cast<std::uint64_t>(index));
}

std::uint64_t swap_key(std::uint64_t seed, int swarm) {
  return fold(fold(seed, swap_tag), static_cast<std::uint64_t>(swarm));
}

Rng particle_rng(std::uint64_t seed, int swarm, int index) {
  return Rng(particle_key(seed, swarm, index));
}

Rng swap_rng(std::uint64_t seed, int swarm) { return Rng(swap_key(seed, swarm)); }

}  // namespace gs::swarm
