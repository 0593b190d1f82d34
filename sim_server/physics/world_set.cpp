#include "sim_server/physics/world_set.hpp"

#include "sim_server/physics/detail/step_pool.hpp"

#include <stdexcept>
#include <string>

namespace gs::sim::physics {

WorldSet::WorldSet(const SimModel& model, int worlds, const WorldOptions& options, int threads) {
  if (worlds < 1 || worlds > 4096) throw std::invalid_argument("world set: worlds = " + std::to_string(worlds) + ", allowed 1..4096");
  if (threads < 1 || threads > 64) throw std::invalid_argument("world set: threads = " + std::to_string(threads) + ", allowed 1..64");
  if (options.threads != 1) throw std::invalid_argument("world set: options.threads must be 1 (got " + std::to_string(options.threads) + ")");
  for (int i = 0; i < worlds; ++i) worlds_.push_back(std::make_unique<World>(model, options));
  pool_ = std::make_unique<detail::StepPool>(threads);
}

WorldSet::~WorldSet() = default;

World& WorldSet::world(int i) {
  if (i < 0 || i >= size()) throw std::out_of_range("world set: no world " + std::to_string(i));
  return *worlds_[static_cast<std::size_t>(i)];
}

int WorldSet::size() const { return static_cast<int>(worlds_.size()); }

void WorldSet::step_all() {
  pool_->run(worlds_.size(), [this](std::size_t i) { worlds_[i]->step(); });
}

}  // namespace gs::sim::physics
