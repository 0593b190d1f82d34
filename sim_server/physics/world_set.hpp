// Independent worlds stepped on several threads: the way to run the particles of a swarm side
// by side on all cores when they never meet (each world has its own field and ball). Worlds
// never share state, so results do not depend on which thread steps which.
#pragma once

#include "sim_server/physics/world.hpp"

#include <memory>
#include <vector>

namespace gs::sim::physics {

namespace detail {
class StepPool;
}

/// A fixed number of Worlds sharing one model, stepped together on `threads` threads (the
/// calling thread is one of them). Not thread safe itself: call it from one thread.
class WorldSet {
 public:
  /// Creates `worlds` empty Worlds (1..4096) with `options` (their `threads` must be 1) and
  /// `threads - 1` helper threads (threads 1..64). Throws std::invalid_argument naming the bad
  /// count and whatever World's constructor throws.
  WorldSet(const SimModel& model, int worlds, const WorldOptions& options, int threads);
  ~WorldSet();
  WorldSet(const WorldSet&) = delete;
  WorldSet& operator=(const WorldSet&) = delete;

  /// World `i` (0-based); throws std::out_of_range.
  [[nodiscard]] World& world(int i);
  /// The number of worlds.
  [[nodiscard]] int size() const;
  /// Steps every world once, on all threads. Returns when all are done.
  void step_all();

 private:
  std::vector<std::unique_ptr<World>> worlds_;
  std::unique_ptr<detail::StepPool> pool_;
};

}  // namespace gs::sim::physics
