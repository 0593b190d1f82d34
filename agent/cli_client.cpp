// `gaitswarm-agent client`: one particle of the distributed PCLPSO run (Algorithm 3 of the gait
// paper). The client loop is gs::cluster::run_client; this file only picks the objective: a
// walk trial on the simulator (objective names starting with "walk"), an external command
// ("command": common/command/command_objective.hpp, any agent's skill, with the simulator of
// --sim or one of its own), or a CLPSO benchmark function (then no simulator is needed). The objective comes from the run's parameters, which
// the swap sends; --objective only tells this client before it joins that it needs no simulator.
#include "agent/cli.hpp"
#include "agent/cli_common.hpp"
#include "agent/runtime/walk_objective.hpp"
#include "common/cluster/client.hpp"
#include "common/cluster/sense.hpp"
#include "common/cluster/messaging.hpp"
#include "common/command/command_objective.hpp"
#include "common/log.hpp"
#include "common/net/framed_session.hpp"

#include <boost/program_options.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>
#include <memory>
#include <nlohmann/json.hpp>

namespace gs::agent {

namespace po = boost::program_options;

namespace {

// an external command per evaluation; one log line each (its fitness, or why it failed: the
// client loop logs that)
cluster::Objective command_objective(const proto::Params& p, const runtime::SessionOptions& session, unsigned short monitor,
                                     const std::shared_ptr<spdlog::logger>& log) {
  command::CommandConfig config = command::parse_command_config(p.swarm.names, nlohmann::json::parse(p.objective_config));
  command::CommandContext context;
  context.host = session.host;
  context.port = session.port;
  context.mport = monitor;
  context.run_seed = p.swarm.seed;
  std::error_code ec;
  context.sim_program = command::sibling_sim_program(std::filesystem::read_symlink("/proc/self/exe", ec).string());
  const bool maximised = config.maximised;
  auto objective = std::make_shared<command::CommandObjective>(std::move(config), std::move(context));
  return [objective, log, maximised, evaluations = 0](std::span<const double> x) mutable {
    const command::CommandRun r = objective->run(x);
    log->info("evaluation {}: fitness {:.9g} ({:.1f} s)", ++evaluations, r.fitness, r.seconds);
    return maximised ? -r.fitness : r.fitness;
  };
}

}  // namespace

int run_client(const std::vector<std::string>& args) {
  po::options_description opts(
      "usage: gaitswarm-agent client --swap HOST:PORT [options]\n\n"
      "One particle of the distributed optimisation: joins its swap, evaluates its positions (a walk\n"
      "trial on the simulator, or a benchmark function) and exchanges pbests until the swap says stop.\n\noptions");
  opts.add_options()("help,h", "show this help")
      ("swap", po::value<std::string>(), "the swap's HOST:PORT (required)")
      ("client", po::value<int>()->default_value(-1), "the particle's index in its swarm (-1: the swap assigns one)")
      ("objective", po::value<std::string>()->default_value(""), "a benchmark name: no simulator is used")
      ("sim", po::value<std::string>()->default_value("127.0.0.1:3100"), "the simulator's agent HOST:PORT")
      ("monitor-port", po::value<unsigned short>()->default_value(3200), "the simulator's monitor (trainer) port")
      ("no-trainer", "place the robot with beam instead of the trainer")
      ("team", po::value<std::string>()->default_value("gaitswarm"), "team name")
      ("unum", po::value<int>()->default_value(0), "uniform number (0: the next free one)")
      ("type", po::value<int>()->default_value(0), "robot type 0..4")
      ("token", po::value<std::string>()->default_value(""), "the run token (else $GAITSWARM_TOKEN)")
      ("eval-delay-ms", po::value<int>()->default_value(0),
       "sleep this long in every benchmark evaluation (emulates a slow fitness for tests and overhead figures)")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, off");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(opts).run(), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "gaitswarm-agent client: " << e.what() << "\n";
    return 1;
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  if (!vm.count("swap")) {
    std::cerr << "gaitswarm-agent client: --swap HOST:PORT is required\n";
    return 1;
  }
  auto log = gs::log::get("client");
  try {
    gs::log::set_level(vm["log-level"].as<std::string>());
    cluster::ClientOptions o;
    std::tie(o.host, o.port) = net::split_host_port(vm["swap"].as<std::string>(), "--swap");
    o.client_id = vm["client"].as<int>();
    o.token = cluster::resolve_token(vm["token"].as<std::string>());

    // the simulator session, used only when the run's objective is a walk
    runtime::SessionOptions session;
    std::tie(session.host, session.port) = net::split_host_port(vm["sim"].as<std::string>(), "--sim");
    session.team = vm["team"].as<std::string>();
    session.unum = vm["unum"].as<int>();
    session.robot_type = vm["type"].as<int>();
    const unsigned short monitor = vm.count("no-trainer") ? 0 : vm["monitor-port"].as<unsigned short>();
    const std::string expected = vm["objective"].as<std::string>();
    const int delay_ms = vm["eval-delay-ms"].as<int>();
    std::shared_ptr<runtime::WalkObjective> walk;
    const cluster::ObjectiveFactory benchmarks = cluster::benchmark_objective_factory();
    cluster::ObjectiveFactory factory = [&](const proto::Params& p) -> cluster::Objective {
      if (!expected.empty() && expected != p.objective)
        throw std::runtime_error("the run's objective is " + p.objective + ", not --objective " + expected);
      if (p.objective == "command") return command_objective(p, session, vm["monitor-port"].as<unsigned short>(), log);
      if (p.objective.rfind("walk", 0) != 0) {
        auto f = benchmarks(p);
        if (delay_ms <= 0) return f;
        return [f, delay_ms](std::span<const double> x) {
          std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
          return f(x);
        };
      }
      session.validate();
      runtime::WalkObjectiveConfig config = runtime::walk_objective_config(p.swarm.names, nlohmann::json::parse(p.objective_config));
      if (p.objective == "walk_targets" && config.targets.empty())
        throw std::runtime_error("the objective walk_targets needs objective_config.trial.targets (the target points)");
      walk = std::make_shared<runtime::WalkObjective>(session, monitor, std::move(config));
      // one line per trial: which robot this particle drives and how it did (gaitswarm-view reads it)
      return [walk, log, trials = 0, notes = SessionNotes{}](std::span<const double> x) mutable {
        const double value = (*walk)(x);
        notes.log(*log, walk->notes());
        const runtime::TrialResult& t = walk->last();
        log->info("trial {} as robot {} {}: F {:.9g}, speed {:.4f} m/s, walked {:.2f} s{}", ++trials,
                  walk->side() == proto::Side::right ? "right" : "left", walk->unum().value_or(0), t.terms.F, t.speed,
                  t.walked, t.fell ? ", fell" : "");
        return value;
      };
    };
    // a walk's speed and falls go with its pbests, so that the master can say how fast gBest walks
    const cluster::MeasuresOf measures = [&walk]() { return walk ? walk->last_measures() : proto::Measures{}; };
    const cluster::ClientResult r = cluster::run_client(o, factory, measures);
    log->info("client {}/{} done ({}): {} evaluations ({} failed), pbest {} {:.9e} ({})", r.swarm_id, r.client_id,
              r.stop_reason, r.evaluations, r.failed, r.sense.quantity, r.sense.report(r.best_fitness), r.sense.word());
    return 0;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 2;
  }
}

}  // namespace gs::agent
