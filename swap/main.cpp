// gaitswarm-swap: the swap program of one swarm (Algorithm 2 of the gait paper).
//   gaitswarm-swap --master HOST:PORT --listen HOST:PORT --swarm ID [--token T] [--port-file F]
#include "common/cluster/messaging.hpp"
#include "common/log.hpp"
#include "common/net/framed_session.hpp"
#include "swap/swap.hpp"

#include <boost/program_options.hpp>
#include <exception>
#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
  try {
    po::options_description opts("gaitswarm-swap");
    opts.add_options()
      ("help,h", "print this help")
      ("master", po::value<std::string>(), "the master's HOST:PORT (required)")
      ("listen", po::value<std::string>()->default_value("127.0.0.1:0"), "HOST:PORT the clients connect to (port 0: any)")
      ("swarm", po::value<int>(), "this swarm's id, 0 to n-1 (required)")
      ("token", po::value<std::string>()->default_value(""), "the run token (else $GAITSWARM_TOKEN)")
      ("master-timeout", po::value<double>()->default_value(600.0), "seconds to wait for the master's params")
      ("port-file", po::value<std::string>()->default_value(""), "write the bound port to this file")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, critical, off");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help") || !vm.count("master") || !vm.count("swarm")) {
      std::cout << "usage: gaitswarm-swap --master HOST:PORT --listen HOST:PORT --swarm ID [options]\n" << opts << '\n';
      return vm.count("help") ? 0 : 1;
    }
    gs::log::set_level(vm["log-level"].as<std::string>());

    // options, then the run
    gs::swap::SwapOptions o;
    std::tie(o.master_host, o.master_port) = gs::net::split_host_port(vm["master"].as<std::string>(), "--master");
    std::tie(o.listen_host, o.listen_port) = gs::net::split_host_port(vm["listen"].as<std::string>(), "--listen");
    o.swarm_id = vm["swarm"].as<int>();
    o.token = gs::cluster::resolve_token(vm["token"].as<std::string>());
    o.master_timeout_s = vm["master-timeout"].as<double>();
    o.port_file = vm["port-file"].as<std::string>();
    gs::swap::Swap swap(o);
    return swap.run();
  } catch (const std::exception& e) {
    gs::log::get("swap")->error("{}", e.what());
    return 2;
  }
}
