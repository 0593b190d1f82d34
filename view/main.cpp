// gaitswarm-view: a live browser view of a simulator's scene (its monitor port) and, with --run,
// of a run's progress. See view/app.hpp for the wiring and view/frames.hpp for what the page gets.
#include <boost/program_options.hpp>
#include <csignal>
#include <iostream>

#include "common/log.hpp"
#include "common/net/framed_session.hpp"
#include "view/app.hpp"
#include "view/assets.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  po::options_description desc(
      "gaitswarm-view: watch the robots of an rcssserver3d-compatible simulator (gaitswarm-sim or the real\n"
      "rcssserver3d) in a browser, and with --run a run's progress: gBest and each swarm's lBest against\n"
      "evaluations, the best gait and each robot's particle.\n"
      "usage: gaitswarm-view --sim HOST:PORT [--run DIR] [--http 127.0.0.1:8080]\n"
      "       gaitswarm-view --log FILE [--run DIR] [--http 127.0.0.1:8080]   play a monitor log\n\noptions");
  desc.add_options()("help,h", "show this help")
      ("sim", po::value<std::string>(), "the simulator's monitor port HOST:PORT (gaitswarm-sim --monitor-port; required unless --log)")
      ("log", po::value<std::string>(), "play this monitor log instead (rcssserver3d's sparkmonitor.log, gaitswarm-sim or "
       "gaitswarm-agent --monitor-log): play, pause, speed 0.25-8x and seek on the page's time bar; --sim is then not needed")
      ("log-step", po::value<double>(), "seconds between two lines of the --log (default: from the game clock when it "
       "runs, else 0.2 s, rcssserver3d's $monitorLoggerStep)")
      ("run", po::value<std::string>()->default_value(""), "a run folder (gaitswarm-master --out): history.jsonl, best.json, logs/")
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
    if (!vm.count("sim") && !vm.count("log"))
      throw std::invalid_argument("--sim HOST:PORT is required (the simulator's monitor port), or --log FILE");
    if (vm.count("sim") && vm.count("log")) throw std::invalid_argument("--sim and --log exclude each other");
    gs::log::set_level(vm["log-level"].as<std::string>());
    gs::view::AppOptions o;
    if (vm.count("sim")) std::tie(o.monitor.host, o.monitor.port) = gs::net::split_host_port(vm["sim"].as<std::string>(), "--sim");
    if (vm.count("log")) o.log_file = vm["log"].as<std::string>();
    if (vm.count("log-step")) o.log_step = vm["log-step"].as<double>();
    std::tie(o.web.bind, o.web.port) = gs::net::split_host_port(vm["http"].as<std::string>(), "--http");
    o.run_dir = vm["run"].as<std::string>();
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
