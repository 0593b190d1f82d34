// gaitswarm-master: the master of PCLPSO (Algorithm 1 of the gait paper). Today it runs the
// whole optimisation in one process (--in-process); the distributed mode (--listen) comes later.
#include "common/log.hpp"
#include "master/cli_in_process.hpp"

#include <boost/program_options.hpp>
#include <exception>
#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
  try {
    // options: the modes, then the in-process mode's settings
    po::options_description general("gaitswarm-master");
    general.add_options()
      ("help,h", "print this help")
      ("in-process", "run every swarm and particle in this process on a benchmark function")
      ("listen", po::value<std::string>(),
       "distributed master on HOST:PORT (Algorithm 1 over the network): not in yet")
      ("log-level", po::value<std::string>()->default_value("info"),
       "trace, debug, info, warn, error, critical, off");
    po::options_description all;
    all.add(general).add(gs::master::in_process_options());
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, all), vm);
    po::notify(vm);

    // dispatch on the mode
    if (vm.count("help") || argc == 1) {
      std::cout << "usage: gaitswarm-master --in-process [options]\n" << all << '\n';
      return 0;
    }
    gs::log::set_level(vm["log-level"].as<std::string>());
    if (vm.count("listen")) {
      std::cerr << "gaitswarm-master: the distributed mode (--listen) is not in yet; "
                   "use --in-process\n";
      return 2;
    }
    if (!vm.count("in-process")) {
      std::cerr << "gaitswarm-master: choose a mode: --in-process (see --help)\n";
      return 2;
    }
    return gs::master::run_in_process(gs::master::read_in_process(vm), std::cout);
  } catch (const std::exception& e) {
    std::cerr << "gaitswarm-master: " << e.what() << '\n';
    return 1;
  }
}
