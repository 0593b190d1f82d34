// gaitswarm-sim: an rcssserver3d-compatible simulator of NAO robots. Serves the agent port and
// the monitor port (sim_server/net/server.hpp), or with --bench steps the world headless and
// prints its speed (sim_server/bench.hpp).
#include <boost/program_options.hpp>
#include <exception>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <thread>
#include <vector>

#include "common/log.hpp"
#include "proto/monitor_log.hpp"
#include "sim_server/bench.hpp"
#include "sim_server/serve.hpp"

namespace po = boost::program_options;

namespace {
// the cores this process may use, at most 16 (the World's limit)
int cores() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(std::min(n, 16u));
}
// --clock-origin: seconds, or 'random' (200..3000 s from the seed, on a stream of its own so that
// the noise models draw as without it)
double parse_clock_origin(const std::string& text, std::uint64_t seed) {
  if (text == "random") {
    std::mt19937_64 rng(seed ^ 0x636c6f636b6f7267ULL);
    return std::round(std::uniform_real_distribution<double>(200.0, 3000.0)(rng) * 100.0) / 100.0;
  }
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v >= 0.0 && v <= 1e6))
    throw std::invalid_argument("--clock-origin '" + text + "' is neither 'random' nor a time in 0..1e6 s");
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    po::options_description desc(
        "gaitswarm-sim: an rcssserver3d-compatible simulator of NAO robots (ODE physics)\n"
        "usage: gaitswarm-sim [options]          serve agents on --agent-port and monitors on --monitor-port\n"
        "       gaitswarm-sim --bench [options]  step the world headless and print its speed\n\noptions");
    desc.add_options()("help,h", "show this help")
        ("agent-port", po::value<unsigned short>()->default_value(3100), "agent port (0: any free port)")
        ("monitor-port", po::value<unsigned short>()->default_value(3200), "monitor and trainer port")
        ("bind", po::value<std::string>()->default_value("127.0.0.1"), "listen address of both ports")
        ("sync", "sync mode: a cycle runs once every agent has sent (syn)")
        ("real-time", "real-time mode: 50 cycles per wall second (the default)")
        ("sync-timeout-ms", po::value<int>()->default_value(2000), "sync mode: how long to wait for an agent's (syn)")
        ("port-file", po::value<std::string>()->default_value(""), "write the bound ports (\"AGENT MONITOR\") to this file")
        ("monitor-interval", po::value<int>()->default_value(1), "a monitor update every this many cycles")
        ("monitor-log", po::value<std::string>()->default_value(""),
         "write the monitor stream to this file as rcssserver3d's sparkmonitor.log ($recordLogfile): one message a "
         "line, a full state first, when robots join or leave and every 3 s, an update otherwise (gaitswarm-view --log "
         "and RoboViz play it)")
        ("monitor-log-step", po::value<double>()->default_value(gs::proto::kMonitorLogStep, "0.2"),
         "seconds of simulation time between two --monitor-log lines, a multiple of the 0.02 s cycle "
         "(rcssserver3d's $monitorLoggerStep)")
        ("no-robot-collisions", "robots touch only the field and the ball (swarm training side by side)")
        ("sense-mypos", "send ground truth in See: mypos and myorien, the camera's (head's) position and heading "
                        "(rcssserver3d's SenseMyPos and SenseMyOrien)")
        ("sense-ballpos", "send ground truth in See: ballpos (rcssserver3d's SenseBallPos)")
        ("vision-noise", "add the real server's noise to See")
        ("beam-noise", "add the real server's noise to beams")
        ("threads", po::value<int>()->default_value(0),
         "threads stepping the robots side by side with --no-robot-collisions (0: one per core, at most 16); "
         "the results are the same for every count")
        ("ode-threads", po::value<int>()->default_value(1),
         "ODE's own threaded island stepping of the one shared world (robot collisions on); faster with many "
         "robots, but not bit-reproducible")
        ("seed", po::value<std::uint64_t>()->default_value(1), "seed of the noise models (and of --clock-origin random)")
        ("clock", po::value<std::string>()->default_value("exact"),
         "the perceptions' clock (time (now T)): 'exact' (cycles x 0.02 s) or 'float32', rcssserver3d's: a float "
         "to which 0.02f is added each cycle, so that far from 0 one step in about 500 reads 0.03 or 0.01 s "
         "(the physics steps 0.02 s either way; docs/transfer.md)")
        ("clock-origin", po::value<std::string>()->default_value("0"),
         "the clock's reading at the start, s, or 'random': drawn with --seed from 200..3000 s, where a "
         "free-running rcssserver3d's clock stands when its first agent connects (it spins idle until then)")
        ("bench", "step the world headless and print cycles/s, real-time factor and ODE share")
        ("robots", po::value<std::vector<int>>()->multitoken(), "--bench: robot counts (default: 1 11 22)")
        ("cycles", po::value<int>()->default_value(2000), "--bench: cycles per run")
        ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, off");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    po::notify(vm);
    gs::log::set_level(vm["log-level"].as<std::string>());
    if (vm.count("sync") && vm.count("real-time")) throw std::invalid_argument("--sync and --real-time exclude each other");
    const gs::sim::physics::SimModel model = gs::sim::physics::make_sim_model();

    const int threads = vm["threads"].as<int>() == 0 ? cores() : vm["threads"].as<int>();

    // the headless benchmark: each robot count in one World on one thread and on --threads (at
    // least 2), and as a WorldSet of one-robot Worlds on as many threads
    if (vm.count("bench")) {
      const std::vector<int> counts = vm.count("robots") ? vm["robots"].as<std::vector<int>>() : std::vector<int>{1, 11, 22};
      const int cycles = vm["cycles"].as<int>();
      const int many = std::max(2, threads);
      for (int n : counts) {
        const auto one = gs::sim::run_bench(model, n, cycles, 1);
        std::cout << gs::sim::format_bench(one) << "\n";
        const auto world = gs::sim::run_bench(model, n, cycles, many);
        std::cout << gs::sim::format_bench(world) << "\n";
        const auto set = gs::sim::run_bench(model, n, cycles, many, true);
        std::cout << gs::sim::format_bench(set) << "\n";
        std::cout << "robots " << n << ": speed-up on " << many << " threads / 1 thread = " << world.cycles_per_second / one.cycles_per_second
                  << " (one world, as the server steps), " << set.cycles_per_second / one.cycles_per_second << " (world set)\n";
      }
      return 0;
    }

    // the server
    gs::sim::physics::WorldOptions world;
    world.robot_collisions = vm.count("no-robot-collisions") == 0;
    world.ground_truth = vm.count("sense-mypos") > 0;
    world.ground_truth_ball = vm.count("sense-ballpos") > 0;
    world.vision_noise = vm.count("vision-noise") > 0;
    world.beam_noise = vm.count("beam-noise") > 0;
    world.threads = threads;
    world.ode_threads = vm["ode-threads"].as<int>();
    world.seed = vm["seed"].as<std::uint64_t>();
    const std::string clock = vm["clock"].as<std::string>();
    if (clock == "float32") world.clock = gs::sim::physics::ClockMode::float32;
    else if (clock != "exact") throw std::invalid_argument("--clock '" + clock + "' is not one of exact, float32");
    world.clock_origin = parse_clock_origin(vm["clock-origin"].as<std::string>(), world.seed);
    gs::sim::net::ServerOptions server;
    server.bind = vm["bind"].as<std::string>();
    server.agent_port = vm["agent-port"].as<unsigned short>();
    server.monitor_port = vm["monitor-port"].as<unsigned short>();
    server.sync = vm.count("sync") > 0;
    server.sync_timeout = std::chrono::milliseconds(vm["sync-timeout-ms"].as<int>());
    server.monitor_interval = vm["monitor-interval"].as<int>();
    server.monitor_log = vm["monitor-log"].as<std::string>();
    server.monitor_log_interval = gs::proto::monitor_log_cycles(vm["monitor-log-step"].as<double>());
    return gs::sim::serve(model, world, server, vm["port-file"].as<std::string>());
  } catch (const std::exception& e) {
    std::cerr << "gaitswarm-sim: " << e.what() << "\n";
    return 1;
  }
}
