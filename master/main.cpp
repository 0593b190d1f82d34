// gaitswarm-master: the master of PCLPSO (Algorithm 1 of the gait paper). Two modes:
//   --in-process                 the whole optimisation in this process on a benchmark function;
//   --listen HOST:PORT --out DIR the distributed master of n swap programs (master/master.hpp),
//                                with --config run.json and flags that override it, or
//                                --resume DIR to continue a run from its checkpoint.
#include "common/cluster/messaging.hpp"
#include "common/log.hpp"
#include "common/net/framed_session.hpp"
#include "master/cli_in_process.hpp"
#include "master/master.hpp"
#include "master/run_config.hpp"

#include <boost/program_options.hpp>
#include <exception>
#include <filesystem>
#include <iostream>

namespace po = boost::program_options;

namespace {

// the distributed mode: the run config (file, then flags) or the checkpoint, then the master
int run_distributed(const po::variables_map& vm) {
  gs::master::MasterOptions o;
  std::tie(o.listen_host, o.listen_port) = gs::net::split_host_port(vm["listen"].as<std::string>(), "--listen");
  o.token = gs::cluster::resolve_token(vm["token"].as<std::string>());
  o.port_file = vm["port-file"].as<std::string>();
  if (vm.count("resume")) {
    o.resume = true;
    o.out_dir = vm["resume"].as<std::string>();
  } else {
    if (!vm.count("out")) throw std::invalid_argument("--listen needs --out DIR (or --resume DIR)");
    o.out_dir = vm["out"].as<std::string>();
    // the file, a flag given over its key (the same flags and reader as --in-process)
    o.config = gs::master::run_config_of(vm);
  }
  gs::master::Master master(std::move(o));
  return master.run();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    // options: the modes, then the in-process mode's settings
    po::options_description general("gaitswarm-master");
    general.add_options()
      ("help,h", "print this help")
      ("in-process", "run every swarm and particle in this process on a benchmark function")
      ("listen", po::value<std::string>(), "distributed master on HOST:PORT (Algorithm 1 over the network)")
      ("config", po::value<std::string>(), "the run config (run.json; configs/ has examples); the flags below override its keys")
      ("out", po::value<std::string>(), "output folder: history.jsonl, best.json, checkpoint.json")
      ("resume", po::value<std::string>(), "continue the run whose output folder is DIR from its checkpoint")
      ("token", po::value<std::string>()->default_value(""), "the run token (else $GAITSWARM_TOKEN)")
      ("port-file", po::value<std::string>()->default_value(""), "write the bound port to this file")
      ("log-level", po::value<std::string>()->default_value("info"),
       "trace, debug, info, warn, error, critical, off");
    po::options_description all;
    all.add(general).add(gs::master::in_process_options());
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, all), vm);
    po::notify(vm);

    // dispatch on the mode
    if (vm.count("help") || argc == 1) {
      std::cout << "usage: gaitswarm-master --in-process [options]\n"
                   "       gaitswarm-master --listen HOST:PORT --out DIR [--config run.json] [flags]\n"
                   "       gaitswarm-master --listen HOST:PORT --resume DIR\n"
                << all << '\n';
      return 0;
    }
    gs::log::set_level(vm["log-level"].as<std::string>());
    if (vm.count("listen")) return run_distributed(vm);
    if (!vm.count("in-process")) {
      std::cerr << "gaitswarm-master: choose a mode: --in-process or --listen (see --help)\n";
      return 2;
    }
    return gs::master::run_in_process(gs::master::read_in_process(vm), std::cout);
  } catch (const std::exception& e) {
    gs::log::get("master")->error("{}", e.what());
    return 1;
  }
}
