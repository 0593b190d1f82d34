// Helper threads that run the items of a parallel stage: the partitions of a World, the Worlds
// of a WorldSet. Items are handed out through an atomic counter, so any thread may take any
// item; the items never share state, which keeps the results independent of the scheduling.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>

namespace gs::sim::physics::detail {

class StepPool {
 public:
  /// `threads - 1` helper threads (none for 1), each with ODE's per-thread data.
  explicit StepPool(int threads);
  ~StepPool();
  StepPool(const StepPool&) = delete;
  StepPool& operator=(const StepPool&) = delete;

  /// Runs fn(i) for i in [0, count) on the calling thread and the helpers; returns when all are
  /// done and rethrows the first exception one of them threw.
  void run(std::size_t count, const std::function<void(std::size_t)>& fn);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace gs::sim::physics::detail
