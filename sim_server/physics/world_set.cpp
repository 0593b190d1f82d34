#include "sim_server/physics/world_set.hpp"

#include <ode/ode.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace gs::sim {
namespace detail {

/// Helper threads that each step their share of the worlds once per generation.
struct WorldSetPool {
  std::mutex mutex;
  std::condition_variable start;
  std::condition_variable done;
  std::uint64_t generation = 0;
  int busy = 0;
  bool stop = false;
  std::vector<std::thread> threads;
};

}  // namespace detail

namespace {
void step_share(std::vector<std::unique_ptr<World>>& worlds, std::size_t thread, std::size_t threads) {
  for (std::size_t i = thread; i < worlds.size(); i += threads) worlds[i]->step();
}
}  // namespace

WorldSet::WorldSet(const SimModel& model, int worlds, const WorldOptions& options, int threads)
    : pool_(std::make_unique<detail::WorldSetPool>()) {
  if (worlds < 1 || worlds > 4096) throw std::invalid_argument("world set: worlds = " + std::to_string(worlds) + ", allowed 1..4096");
  if (threads < 1 || threads > 64) throw std::invalid_argument("world set: threads = " + std::to_string(threads) + ", allowed 1..64");
  if (options.threads != 1) throw std::invalid_argument("world set: options.threads must be 1 (got " + std::to_string(options.threads) + ")");
  for (int i = 0; i < worlds; ++i) worlds_.push_back(std::make_unique<World>(model, options));

  // helpers 1..threads-1 wait for a new generation, step their share, report back
  const auto n = static_cast<std::size_t>(threads);
  for (std::size_t t = 1; t < n; ++t)
    pool_->threads.emplace_back([this, t, n] {
      dAllocateODEDataForThread(dAllocateMaskAll);
      std::uint64_t seen = 0;
      for (;;) {
        {
          std::unique_lock lock(pool_->mutex);
          pool_->start.wait(lock, [&] { return pool_->stop || pool_->generation != seen; });
          if (pool_->stop) break;
          seen = pool_->generation;
        }
        step_share(worlds_, t, n);
        std::lock_guard lock(pool_->mutex);
        if (--pool_->busy == 0) pool_->done.notify_one();
      }
      dCleanupODEAllDataForThread();
    });
}

WorldSet::~WorldSet() {
  {
    std::lock_guard lock(pool_->mutex);
    pool_->stop = true;
  }
  pool_->start.notify_all();
  for (auto& t : pool_->threads) t.join();
}

World& WorldSet::world(int i) {
  if (i < 0 || i >= size()) throw std::out_of_range("world set: no world " + std::to_string(i));
  return *worlds_[static_cast<std::size_t>(i)];
}

int WorldSet::size() const { return static_cast<int>(worlds_.size()); }

void WorldSet::step_all() {
  const std::size_t n = pool_->threads.size() + 1;
  {
    std::lock_guard lock(pool_->mutex);
    pool_->busy = static_cast<int>(n - 1);
    ++pool_->generation;
  }
  pool_->start.notify_all();
  step_share(worlds_, 0, n);
  std::unique_lock lock(pool_->mutex);
  pool_->done.wait(lock, [&] { return pool_->busy == 0; });
}

}  // namespace gs::sim
