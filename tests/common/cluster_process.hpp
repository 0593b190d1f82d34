// Helpers of the cluster's process tests: the process helpers (tests/support/process.hpp) and a
// whole cluster on loopback (master, swaps, clients as real processes).
#pragma once

#include "tests/support/process.hpp"

// ---- a whole cluster on loopback -------------------------------------------------------------------

#include <nlohmann/json.hpp>
#include <regex>

#include "common/swarm/benchmarks.hpp"
#include "common/swarm/generation_runner.hpp"

namespace gs::test {

/// Master, swaps and benchmark clients of one run, as real processes (paths from the build).
struct ClusterRun {
  std::string dir;
  int swarms = 2;
  int particles = 4;
  int period = 5;
  int iterations = 20;
  int dim = 5;
  int seed = 7;
  int delay_ms = 0;
  std::string objective = "rastrigin";
  std::string algorithm = "clpso";       // any of swarm::algorithm_names()
  std::string algorithm_config = "{}";   // a generational algorithm's settings
  std::string token = "test-token";
  std::vector<std::string> extra_master;  // more master flags
  std::vector<std::string> extra_client;  // more client flags
  Process master;
  std::string master_port;
  std::vector<Process> swaps;
  std::vector<std::string> swap_ports;
  std::vector<std::vector<Process>> clients;
  int master_starts = 0;

  std::string out() const { return dir + "/out"; }

  /// The in-process runner on the same run: the reference the transport must not change.
  [[nodiscard]] swarm::RunResult reference() const {
    // the defaults, as a master without a config file has them (the released code's variant)
    auto p = swarm::default_params(swarm::parse_algorithm(algorithm));
    p.algorithm_config = algorithm_config;
    p.swarms = swarms;
    p.particles = particles;
    p.migration_period = period;
    p.max_iterations = iterations;
    p.seed = static_cast<std::uint64_t>(seed);
    const auto bench = swarm::make_benchmark(objective, dim);
    swarm::apply_ranges(p, bench);
    return swarm::run_swarms(p, swarm::serial_evaluator(bench.function));
  }

  /// For a generational algorithm: the run config naming it (written to dir/algorithm.json and
  /// passed with --config), merged with `more` keys (e.g. timeouts).
  void use_algorithm_config(const nlohmann::json& more = nlohmann::json::object()) {
    nlohmann::json c = more;
    c["algorithm"] = algorithm;
    c["algorithm_config"] = nlohmann::json::parse(algorithm_config);
    std::ofstream(dir + "/algorithm.json") << c.dump();
    extra_master = {"--config", dir + "/algorithm.json"};
  }

  void start_master(bool resume = false) {
    std::filesystem::remove(dir + "/master.port");
    std::vector<std::string> a = {GS_MASTER_EXE, "--listen", "127.0.0.1:" + (master_port.empty() ? std::string("0") : master_port),
                                  "--token", token, "--port-file", dir + "/master.port"};
    if (resume) {
      a.insert(a.end(), {"--resume", out()});
    } else {
      a.insert(a.end(), {"--out", out(), "--swarms", std::to_string(swarms), "--particles", std::to_string(particles),
                         "--migration-period", std::to_string(period), "--iterations", std::to_string(iterations),
                         "--objective", objective, "--dim", std::to_string(dim), "--seed", std::to_string(seed)});
      a.insert(a.end(), extra_master.begin(), extra_master.end());
    }
    master = spawn(a, dir + "/master" + std::to_string(master_starts++) + ".log");
    master_port = wait_port(dir + "/master.port");
  }

  void start_swaps() {
    swaps.resize(static_cast<std::size_t>(swarms));
    swap_ports.resize(static_cast<std::size_t>(swarms));
    for (int s = 0; s < swarms; ++s) {
      const std::string pf = dir + "/swap" + std::to_string(s) + ".port";
      swaps[static_cast<std::size_t>(s)] =
          spawn({GS_SWAP_EXE, "--master", "127.0.0.1:" + master_port, "--swarm", std::to_string(s), "--token", token,
                 "--port-file", pf},
                dir + "/swap" + std::to_string(s) + ".log");
      swap_ports[static_cast<std::size_t>(s)] = wait_port(pf);
    }
  }

  /// Starts swap `s` again on the port it had (its clients reconnect there); its log gets `log_suffix`.
  void restart_swap(int s, const std::string& log_suffix) {
    const std::string pf = dir + "/swap" + std::to_string(s) + ".port";
    std::filesystem::remove(pf);
    swaps[static_cast<std::size_t>(s)] =
        spawn({GS_SWAP_EXE, "--master", "127.0.0.1:" + master_port, "--swarm", std::to_string(s), "--token", token,
               "--listen", "127.0.0.1:" + swap_ports[static_cast<std::size_t>(s)], "--port-file", pf},
              dir + "/swap" + std::to_string(s) + log_suffix + ".log");
    (void)wait_port(pf);
  }

  Process start_client(int s, int j, const std::string& log_suffix = "") {
    std::vector<std::string> a = {GS_AGENT_EXE, "client", "--swap", "127.0.0.1:" + swap_ports[static_cast<std::size_t>(s)],
                                  "--client", std::to_string(j), "--objective", objective, "--token", token,
                                  "--eval-delay-ms", std::to_string(delay_ms)};
    a.insert(a.end(), extra_client.begin(), extra_client.end());
    return spawn(a, dir + "/client" + std::to_string(s) + "-" + std::to_string(j) + log_suffix + ".log");
  }

  void start_clients() {
    clients.assign(static_cast<std::size_t>(swarms), {});
    for (int s = 0; s < swarms; ++s)
      for (int j = 0; j < particles; ++j) clients[static_cast<std::size_t>(s)].push_back(start_client(s, j));
  }

  void start_all() {
    start_master();
    start_swaps();
    start_clients();
  }

  /// Waits for every process to end; returns the master's exit code (the others must exit 0).
  int wait_all(double seconds, std::vector<int>* others = nullptr) {
    const int rc = wait_exit(master, seconds);
    for (auto& p : swaps) {
      const int r = p.pid > 0 ? wait_exit(p, 10.0) : 0;
      if (others) others->push_back(r);
    }
    for (auto& cs : clients)
      for (auto& p : cs) {
        const int r = p.pid > 0 ? wait_exit(p, 10.0) : 0;  // a killed one is not waited for
        if (others) others->push_back(r);
      }
    return rc;
  }

  /// Kills whatever still runs (a failed test).
  ~ClusterRun() {
    kill_process(master);
    for (auto& p : swaps) kill_process(p);
    for (auto& cs : clients)
      for (auto& p : cs) kill_process(p);
  }

  /// The lines of history.jsonl.
  std::vector<nlohmann::json> history() const {
    std::vector<nlohmann::json> out_lines;
    std::istringstream in(read_text(out() + "/history.jsonl"));
    std::string line;
    while (std::getline(in, line)) out_lines.push_back(nlohmann::json::parse(line));
    return out_lines;
  }

  /// Every log line at level error or critical, from every process.
  std::vector<std::string> logged_errors() const {
    std::vector<std::string> found;
    const std::regex level(R"(\b(error|critical)\s+\[)");
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() != ".log") continue;
      std::istringstream in(read_text(e.path().string()));
      std::string line;
      while (std::getline(in, line))
        if (std::regex_search(line, level)) found.push_back(e.path().filename().string() + ": " + line);
    }
    return found;
  }

  /// All the logs' text.
  std::string all_logs() const {
    std::string t;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".log") t += read_text(e.path().string());
    return t;
  }
};

}  // namespace gs::test
