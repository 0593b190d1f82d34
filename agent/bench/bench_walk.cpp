// gs-bench-walk: times the walk engine. Prints the time to plan one step (one receding-window
// solve with its references) and to compute one 20 ms cycle's targets (CoM, ZMP, feet, IK).
#include <chrono>
#include <cstdio>

#include "agent/walk/walk_engine.hpp"

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

}  // namespace

int main() {
  using namespace gs::agent::walk;
  const auto geometry = LegGeometry::from_model(gs::model::nao_models().type(0));
  const GaitParams params = gait_preset("constant-height");
  const StepRequest request{0.1, 0.0, 0.0};
  constexpr int steps = 54;  // about 10 s of walking
  constexpr int repeats = 200;
  volatile double sink = 0.0;

  // planning: every window of a 10 s walk, divided by the number of windows
  double plan_time = 0.0;
  std::size_t windows = 0;
  for (int r = 0; r < repeats; ++r) {
    WalkEngine engine(params, geometry, request, steps);
    windows = engine.footsteps().steps.size() + 1;
    const auto t0 = clock_type::now();
    engine.plan_all();
    plan_time += seconds_since(t0);
    sink = sink + engine.targets_at(1.0).com.x();
  }
  const double per_step = plan_time / (repeats * static_cast<double>(windows));

  // one 20 ms cycle on a planned engine, and amortised with the planning included
  WalkEngine planned(params, geometry, request, steps);
  planned.plan_all();
  const int cycles = static_cast<int>(planned.end_time() / 0.02);
  auto t0 = clock_type::now();
  for (int r = 0; r < repeats; ++r)
    for (int c = 0; c < cycles; ++c) sink = sink + planned.targets_at(0.02 * c).joints[3];
  const double per_cycle = seconds_since(t0) / (repeats * static_cast<double>(cycles));
  t0 = clock_type::now();
  for (int r = 0; r < repeats; ++r) {
    WalkEngine lazy(params, geometry, request, steps);
    for (int c = 0; c < cycles; ++c) sink = sink + lazy.targets_at(0.02 * c).joints[3];
  }
  const double per_cycle_lazy = seconds_since(t0) / (repeats * static_cast<double>(cycles));

  std::printf("walk engine, robot type 0, constant-height gait, dt = 5 ms, preview 8 steps\n");
  std::printf("plan one step (window solve):           %8.2f us\n", 1e6 * per_step);
  std::printf("one 20 ms cycle's targets (planned):    %8.2f us\n", 1e6 * per_cycle);
  std::printf("one 20 ms cycle incl. lazy planning:    %8.2f us (construction included, %d cycles)\n",
              1e6 * per_cycle_lazy, cycles);
  return sink == 12345.678 ? 1 : 0;
}
