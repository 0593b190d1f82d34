#include "common/swarm/particle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gs::swarm {
namespace {

void check_pool(const Params& params, const LocalPool& pool) {
  if (pool.size() != static_cast<std::size_t>(params.particles))
    throw std::invalid_argument("Particle::step: the LocalPool has " + std::to_string(pool.size()) +
                                " entries, the swarm " + std::to_string(params.particles));
  for (std::size_t j = 0; j < pool.size(); ++j)
    if (pool[j].position.size() != params.lower.size())
      throw std::invalid_argument("Particle::step: LocalPool entry " + std::to_string(j) + " has " +
                                  std::to_string(pool[j].position.size()) + " coordinates, not " +
                                  std::to_string(params.lower.size()));
}

// a particle other than `self`, uniform over the k - 1 others
int other_than(Rng& rng, int self, int particles) {
  const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(particles - 1)));
  return j >= self ? j + 1 : j;
}

}  // namespace

std::size_t best_index(const std::vector<PoolEntry>& pool) {
  if (pool.empty()) throw std::invalid_argument("best_index: the pool is empty");
  std::size_t best = 0;
  for (std::size_t j = 1; j < pool.size(); ++j)
    if (pool[j].fitness < pool[best].fitness) best = j;
  return best;
}

Particle::Particle(const Params& params, ParticleId id)
    : id_(id), rng_(particle_rng(params.seed, id.swarm, id.index)) {
  validate(params);
  if (id.swarm < 0 || id.swarm >= params.swarms || id.index < 0 || id.index >= params.particles)
    throw std::invalid_argument("Particle: id (" + std::to_string(id.swarm) + ", " +
                                std::to_string(id.index) + ") is outside " +
                                std::to_string(params.swarms) + " swarms of " +
                                std::to_string(params.particles));
  // initial position in the initialisation range, velocity in +-Vmax
  const int dim = params.dimension();
  position_.resize(static_cast<std::size_t>(dim));
  velocity_.resize(static_cast<std::size_t>(dim));
  for (int d = 0; d < dim; ++d)
    position_[static_cast<std::size_t>(d)] = rng_.uniform(init_lower(params, d), init_upper(params, d));
  for (int d = 0; d < dim; ++d) {
    const double v = vmax(params, d);
    velocity_[static_cast<std::size_t>(d)] = rng_.uniform(-v, v);
  }
  // a given start (after the draws: every stream stays as it would be without it)
  if (!params.start_position.empty() && id.swarm == 0 && id.index == 0) position_ = params.start_position;
  // pbest starts at the initial position with fitness +inf: the first finite value improves it
  pbest_.position = position_;
}

void Particle::rejoin(const PoolEntry& pbest) {
  if (pbest.position.size() != position_.size())
    throw std::invalid_argument("Particle::rejoin: pbest has " + std::to_string(pbest.position.size()) +
                                " coordinates, expected " + std::to_string(position_.size()));
  // restart from the held pbest, at rest
  pbest_ = pbest;
  position_ = pbest.position;
  std::fill(velocity_.begin(), velocity_.end(), 0.0);
}

bool Particle::in_range(const Params& params) const { return in_search_range(params, position_); }

bool Particle::record(const Params& params, std::optional<double> fitness) {
  // NaN ranks as +inf, so it never improves pbest
  const bool improved = fitness && !std::isnan(*fitness) && *fitness < pbest_.fitness;
  if (improved) {
    pbest_.position = position_;
    pbest_.fitness = *fitness;
    if (params.reset_on_improvement) stall_ = 0;
  } else {
    ++stall_;
  }
  return improved;
}

void Particle::draw_exemplars(const Params& params, const LocalPool& pool) {
  const int dim = params.dimension();
  const int k = params.particles;
  const int self = id_.index;
  const bool others = params.tournament_excludes_self;
  const double pc = learning_probability(params.pc_formula, self, k);
  exemplars_.assign(static_cast<std::size_t>(dim), self);

  // the better of two particles drawn at random: two different others (paper) or any two (code)
  auto tournament = [&]() {
    const int a = others ? other_than(rng_, self, k) : static_cast<int>(rng_.below(static_cast<std::uint64_t>(k)));
    int b = others ? a : static_cast<int>(rng_.below(static_cast<std::uint64_t>(k)));
    while (others && k > 2 && b == a) b = other_than(rng_, self, k);
    return pool[static_cast<std::size_t>(b)].fitness < pool[static_cast<std::size_t>(a)].fitness ? b : a;
  };

  // per dimension: with probability Pc the tournament's winner
  bool learns = false;
  for (int d = 0; d < dim; ++d) {
    if (rng_.uniform() >= pc) continue;
    exemplars_[static_cast<std::size_t>(d)] = tournament();
    learns = true;
  }

  // no dimension learned: one random dimension learns from a random other particle (paper) or
  // from a tournament's winner (code)
  if (!learns) {
    const auto d = static_cast<std::size_t>(rng_.below(static_cast<std::uint64_t>(dim)));
    exemplars_[d] = others ? other_than(rng_, self, k) : tournament();
  }
  stall_ = 0;
  ++exemplar_draws_;
}

void Particle::step(const Params& params, const LocalPool& pool, std::int64_t iteration) {
  check_pool(params, pool);
  const auto self = static_cast<std::size_t>(id_.index);

  // adopt the migrant gBest that replaced this particle's LocalPool entry
  if (params.adopt_migrant && pool[self].fitness < pbest_.fitness) pbest_ = pool[self];

  // the LocalPool's best entry (lowest fitness, lowest index on ties), for the c2 term
  const std::vector<double>& lbest = pool[best_index(pool)].position;

  // exemplars, drawn on the first move and whenever the counter reaches m
  const bool clpso = params.algorithm == Algorithm::clpso;
  if (clpso && (exemplars_.empty() || stall_ >= params.refresh_gap)) draw_exemplars(params, pool);

  // velocity, clamp, position
  const double w = inertia(params, iteration);
  for (std::size_t d = 0; d < position_.size(); ++d) {
    const double x = position_[d];
    const double guide = clpso ? pool[static_cast<std::size_t>(exemplars_[d])].position[d]
                               : pool[self].position[d];
    double v = w * velocity_[d] + params.c1 * rng_.uniform() * (guide - x);
    if (params.c2 > 0.0) v += params.c2 * rng_.uniform() * (lbest[d] - x);
    const double v_max = vmax(params, static_cast<int>(d));
    velocity_[d] = std::clamp(v, -v_max, v_max);
    position_[d] = x + velocity_[d];
    if (params.boundary == Boundary::clamp && !(position_[d] >= params.lower[d] && position_[d] <= params.upper[d])) {
      position_[d] = std::clamp(position_[d], params.lower[d], params.upper[d]);
      velocity_[d] = 0.0;
    }
  }
}

}  // namespace gs::swarm
