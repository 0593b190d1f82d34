// Headless benchmark of the physics: N moving robots (head and arm motors driven, robot-robot
// collisions off) stepped for C cycles, all in one physics::World (what the server does) on T threads,
// or as N one-robot Worlds of a physics::WorldSet (each with its own field and ball) on T threads.
#pragma once

#include "sim_server/physics/sim_model.hpp"

#include <cstdint>
#include <string>

namespace gs::sim {

/// Figures of one benchmark run.
struct BenchResult {
  int robots = 0;
  int threads = 1;
  bool world_set = false;         ///< N one-robot Worlds instead of one physics::World
  std::uint64_t cycles = 0;
  double wall_seconds = 0.0;
  double cycles_per_second = 0.0;
  double real_time_factor = 0.0;  ///< simulated seconds per wall second
  double ode_share = 0.0;         ///< share of physics::World::step() work (all threads) inside dSpaceCollide and dWorldStep
  double cpu_seconds = 0.0;       ///< process CPU time of the run (all threads)
  std::uint64_t fault_resets = 0;
};

/// Steps `robots` standing robots of type 0 with moving heads and arms for `cycles` cycles on
/// `threads` threads: in one physics::World, or with `world_set` as one physics::World per robot. Throws
/// std::invalid_argument when a count is not positive.
[[nodiscard]] BenchResult run_bench(const physics::SimModel& model, int robots, int cycles, int threads, bool world_set = false);

/// One line of figures for a result.
[[nodiscard]] std::string format_bench(const BenchResult& r);

}  // namespace gs::sim
