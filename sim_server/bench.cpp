#include "sim_server/bench.hpp"

#include "sim_server/physics/world_set.hpp"

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace gs::sim {
namespace {

struct Drive {
  int he1, he2, lae1, rae1, lae2, rae2;
  explicit Drive(const model::RobotType& t)
      : he1(t.joint_index("he1")), he2(t.joint_index("he2")), lae1(t.joint_index("lae1")),
        rae1(t.joint_index("rae1")), lae2(t.joint_index("lae2")), rae2(t.joint_index("rae2")) {}
  // head and arm motors on sines: the robot stays awake and standing
  void apply(physics::World& w, physics::RobotId id, int cycle) const {
    const double s = std::sin(2.0 * std::numbers::pi * cycle / 50.0);
    w.set_effector(id, he1, 1.0 * s);
    w.set_effector(id, he2, -0.5 * s);
    w.set_effector(id, lae1, 2.0 * s);
    w.set_effector(id, rae1, -2.0 * s);
    w.set_effector(id, lae2, 1.0 * s);
    w.set_effector(id, rae2, -1.0 * s);
  }
};

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

BenchResult finish(const physics::SimModel& model, int robots, int threads, int cycles, double wall, double cpu,
                   const std::vector<const physics::World*>& worlds, bool world_set) {
  BenchResult r;
  r.world_set = world_set;
  r.cpu_seconds = cpu;
  r.robots = robots;
  r.threads = threads;
  r.cycles = static_cast<std::uint64_t>(cycles);
  r.wall_seconds = wall;
  r.cycles_per_second = cycles / wall;
  r.real_time_factor = cycles * model.world.step / wall;
  double ode = 0.0, work = 0.0;
  for (const physics::World* w : worlds) {
    ode += w->stats().ode_seconds;
    work += w->stats().work_seconds;
    r.fault_resets += w->stats().fault_resets;
  }
  r.ode_share = work > 0.0 ? ode / work : 0.0;
  return r;
}

}  // namespace

BenchResult run_bench(const physics::SimModel& model, int robots, int cycles, int threads, bool world_set) {
  if (robots < 1 || cycles < 1 || threads < 1)
    throw std::invalid_argument("bench: robots, cycles and threads must be positive (got " + std::to_string(robots) + ", " +
                                std::to_string(cycles) + ", " + std::to_string(threads) + ")");
  physics::WorldOptions opt;
  opt.robot_collisions = false;
  const Drive drive(model.robots.type(0));
  using clock = std::chrono::steady_clock;

  if (!world_set) {
    // all robots in one world, standing side by side 0.9 m apart
    opt.threads = threads;
    physics::World world(model, opt);
    std::vector<physics::RobotId> ids;
    for (int i = 0; i < robots; ++i) {
      ids.push_back(world.add_robot(0, physics::Team::left, i + 1));
      world.reset_robot(ids.back(), -5.0, -10.0 + 0.9 * i, 0.0);
    }
    const auto t0 = clock::now();
    const double c0 = cpu_now();
    for (int c = 0; c < cycles; ++c) {
      for (physics::RobotId id : ids) drive.apply(world, id, c);
      world.step();
    }
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    return finish(model, robots, threads, cycles, wall, cpu_now() - c0, {&world}, false);
  }

  // one robot per world, the worlds spread over the threads
  physics::WorldSet set(model, robots, opt, threads);
  std::vector<physics::RobotId> ids;
  for (int i = 0; i < robots; ++i) {
    ids.push_back(set.world(i).add_robot(0, physics::Team::left, i + 1));
    set.world(i).reset_robot(ids.back(), -5.0, -10.0 + 0.9 * i, 0.0);
  }
  const auto t0 = clock::now();
  const double c0 = cpu_now();
  for (int c = 0; c < cycles; ++c) {
    for (int i = 0; i < robots; ++i) drive.apply(set.world(i), ids[static_cast<std::size_t>(i)], c);
    set.step_all();
  }
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  const double cpu = cpu_now() - c0;
  std::vector<const physics::World*> worlds;
  for (int i = 0; i < robots; ++i) worlds.push_back(&set.world(i));
  return finish(model, robots, threads, cycles, wall, cpu, worlds, true);
}

std::string format_bench(const BenchResult& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "robots %2d  threads %d  %-9s  cycles %6llu  %9.1f cycles/s  RTF %8.2f  in ODE step+collide %5.1f %%  "
                "CPU %.2f s (%.2f cores busy)  resets %llu",
                r.robots, r.threads, r.world_set ? "world set" : "one world", static_cast<unsigned long long>(r.cycles), r.cycles_per_second, r.real_time_factor,
                100.0 * r.ode_share, r.cpu_seconds, r.cpu_seconds / r.wall_seconds, static_cast<unsigned long long>(r.fault_resets));
  return buf;
}

}  // namespace gs::sim
