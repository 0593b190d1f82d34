// gaitswarm-view: a live browser view of a simulator's scene (its monitor port) and, with --run,
// of a run's progress. See view/app.hpp for the wiring and view/frames.hpp for what the page gets.
#include <boost/program_options.hpp>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "common/log.hpp"
#include "common/net/framed_session.hpp"
#include "view/app.hpp"
#include "view/assets.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

// the own simulator's programs, ports and folder from the flags
gs::view::OwnSimOptions own_sim_options(const po::variables_map& vm, const std::string& run) {
  gs::view::OwnSimOptions own;
  if (vm.count("gait")) own.gait = vm["gait"].as<std::string>();
  else own.run_dir = run;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  own.sim_exe = vm.count("sim-exe") ? fs::path(vm["sim-exe"].as<std::string>())
                                    : gs::view::sibling_program(self, "sim_server", "gaitswarm-sim");
  own.agent_exe = vm.count("agent-exe") ? fs::path(vm["agent-exe"].as<std::string>())
                                        : gs::view::sibling_program(self, "agent", "gaitswarm-agent");
  if (own.sim_exe.empty())
    throw std::invalid_argument("no gaitswarm-sim next to " + self.string() + ": build it (cmake --build build --target gaitswarm-sim) or give --sim-exe");
  if (own.agent_exe.empty())
    throw std::invalid_argument("no gaitswarm-agent next to " + self.string() + ": build it or give --agent-exe");
  own.pace = vm["pace"].as<double>();
  own.duration = vm["trial-duration"].as<double>();
  own.work_dir = vm["work-dir"].as<std::string>();
  if (own.work_dir.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "gaitswarm-view-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a folder in " + fs::temp_directory_path().string());
    own.work_dir = tmpl;
  }
  own.validate();
  gs::view::choose_ports(own);
  return own;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description desc(
      "gaitswarm-view: watch the robots of an rcssserver3d-compatible simulator (gaitswarm-sim or the real\n"
      "rcssserver3d) in a browser, and with --run a run's progress: gBest and each swarm's lBest against\n"
      "evaluations, the best gait and each robot's particle. Without --sim, --gait FILE (or one --run DIR)\n"
      "starts a simulator and an agent of the view's own and walks that gait (the run's best.json) trial after\n"
      "trial; --run given more than once puts the runs' gBest curves side by side with their config differences.\n"
      "--log FILE plays a recorded monitor log (rcssserver3d's sparkmonitor.log, or --monitor-log of ours).\n"
      "usage: gaitswarm-view --sim HOST:PORT [--run DIR] [--http 127.0.0.1:8080]\n"
      "       gaitswarm-view --gait FILE | --run DIR        (own simulator)\n"
      "       gaitswarm-view --run DIR --run DIR [...]      (runs compared)\n"
      "       gaitswarm-view --log FILE [--run DIR]          (a monitor log played)\n\noptions");
  desc.add_options()("help,h", "show this help")
      ("sim", po::value<std::string>(), "the simulator's monitor port HOST:PORT (gaitswarm-sim --monitor-port)")
      ("log", po::value<std::string>(), "play this monitor log instead (rcssserver3d's sparkmonitor.log, gaitswarm-sim or "
       "gaitswarm-agent --monitor-log): play, pause, speed 0.25-8x and seek on the page's time bar; --sim is then not needed")
      ("log-step", po::value<double>(), "seconds between two lines of the --log (default: from the game clock when it "
       "runs, else 0.2 s, rcssserver3d's $monitorLoggerStep)")
      ("run", po::value<std::vector<std::string>>(), "a run folder (gaitswarm-master --out): history.jsonl, best.json, logs/; more than once: compare them")
      ("gait", po::value<std::string>(), "without --sim: walk this gait (a gait JSON or a best.json) on the view's own simulator")
      ("sim-exe", po::value<std::string>(), "the own simulator's program (default: gaitswarm-sim next to this program in the build tree)")
      ("agent-exe", po::value<std::string>(), "the own agent's program (default: gaitswarm-agent next to this program in the build tree)")
      ("pace", po::value<double>()->default_value(1.0), "the own simulator's walk at this many times real time, 0.1..100")
      ("trial-duration", po::value<double>()->default_value(10.0), "walking time of each of the own agent's trials, s")
      ("work-dir", po::value<std::string>()->default_value(""), "the own simulator's and agent's logs (default: a new folder in /tmp)")
      ("http", po::value<std::string>()->default_value("127.0.0.1:8080"), "where the page is served, HOST:PORT (port 0: any free one)")
      ("fps", po::value<double>()->default_value(30.0), "scene frames per second sent to each browser, 1..120")
      ("three-dir", po::value<std::string>()->default_value(gs::view::default_three_dir().string()),
       "the folder of Debian's libjs-three (build/three.min.js, examples/js/controls/OrbitControls.js)")
      ("web-dir", po::value<std::string>()->default_value(""), "serve index.html, view.js, view.css, log_bar.js from this folder (default: compiled in)")
      ("port-file", po::value<std::string>()->default_value(""), "write the HTTP port to this file once listening")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, off");
  auto log = gs::log::get("view");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    const auto runs = vm.count("run") ? vm["run"].as<std::vector<std::string>>() : std::vector<std::string>{};
    if (!vm.count("sim") && !vm.count("gait") && !vm.count("log") && runs.empty())
      throw std::invalid_argument("--sim HOST:PORT is required (the simulator's monitor port), or --gait FILE, --run DIR or --log FILE");
    if (vm.count("sim") && vm.count("gait"))
      throw std::invalid_argument("--gait walks on the view's own simulator: give it without --sim");
    if (vm.count("log") && (vm.count("sim") || vm.count("gait")))
      throw std::invalid_argument("--log plays a recording: give it without --sim and --gait");
    if (vm.count("log") && runs.size() > 1) throw std::invalid_argument("--log with more than one --run: choose one");
    if (vm.count("gait") && runs.size() > 1) throw std::invalid_argument("--gait with more than one --run: choose one");
    gs::log::set_level(vm["log-level"].as<std::string>());
    gs::view::AppOptions o;
    if (vm.count("log")) o.log_file = vm["log"].as<std::string>();
    if (vm.count("log-step")) o.log_step = vm["log-step"].as<double>();
    std::tie(o.web.bind, o.web.port) = gs::net::split_host_port(vm["http"].as<std::string>(), "--http");
    if (!runs.empty()) o.run_dir = runs.front();
    if (runs.size() > 1) o.compare.assign(runs.begin(), runs.end());
    if (vm.count("sim")) {
      std::tie(o.monitor.host, o.monitor.port) = gs::net::split_host_port(vm["sim"].as<std::string>(), "--sim");
    } else if (runs.size() > 1 || vm.count("log")) {
      o.monitor_enabled = false;  // runs compared only, or a log played
    } else {
      o.own = own_sim_options(vm, runs.empty() ? "" : runs.front());
      o.monitor.port = o.own->monitor_port;
    }
    o.fps = vm["fps"].as<double>();
    o.three_dir = vm["three-dir"].as<std::string>();
    o.web_dir = vm["web-dir"].as<std::string>();
    o.port_file = vm["port-file"].as<std::string>();

    boost::asio::io_context io;
    gs::view::App app(io, o, log);
    boost::asio::signal_set signals(io, SIGINT, SIGTERM);
    signals.async_wait([&](const boost::system::error_code& ec, int sig) {
      if (ec) return;
      log->info("stopping (signal {})", sig);
      app.stop();
    });
    app.start();
    io.run();
    return 0;
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
