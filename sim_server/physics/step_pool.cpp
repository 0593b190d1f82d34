#include "sim_server/physics/detail/step_pool.hpp"

#include <ode/ode.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace gs::sim::physics::detail {

struct StepPool::State {
  std::mutex mutex;
  std::condition_variable start;
  std::condition_variable done;
  std::uint64_t generation = 0;
  int busy = 0;
  bool stop = false;
  const std::function<void(std::size_t)>* fn = nullptr;
  std::size_t count = 0;
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::vector<std::thread> threads;

  void work() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        (*fn)(i);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  }
};

StepPool::StepPool(int threads) : state_(std::make_unique<State>()) {
  State& p = *state_;
  for (int t = 1; t < threads; ++t)
    p.threads.emplace_back([&p] {
      dAllocateODEDataForThread(dAllocateMaskAll);
      std::uint64_t seen = 0;
      for (;;) {
        {
          std::unique_lock lock(p.mutex);
          p.start.wait(lock, [&] { return p.stop || p.generation != seen; });
          if (p.stop) break;
          seen = p.generation;
        }
        p.work();
        std::lock_guard lock(p.mutex);
        if (--p.busy == 0) p.done.notify_one();
      }
      dCleanupODEAllDataForThread();
    });
}

StepPool::~StepPool() {
  {
    std::lock_guard lock(state_->mutex);
    state_->stop = true;
  }
  state_->start.notify_all();
  for (auto& t : state_->threads) t.join();
}

void StepPool::run(std::size_t count, const std::function<void(std::size_t)>& fn) {
  State& p = *state_;
  if (p.threads.empty() || count < 2) {
    for (std::size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  {
    std::lock_guard lock(p.mutex);
    p.fn = &fn;
    p.count = count;
    p.next = 0;
    p.error = nullptr;
    p.busy = static_cast<int>(p.threads.size());
    ++p.generation;
  }
  p.start.notify_all();
  p.work();
  std::unique_lock lock(p.mutex);
  p.done.wait(lock, [&] { return p.busy == 0; });
  p.fn = nullptr;
  if (p.error) std::rethrow_exception(std::exchange(p.error, nullptr));
}

}  // namespace gs::sim::physics::detail
