// gaitswarm-agent: one NAO client of the gait optimisation. A thin dispatcher: the first
// argument names a subcommand, which gets the remaining arguments.
#include <exception>
#include <iomanip>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "agent/cli.hpp"
#include "common/log.hpp"

namespace {

struct Subcommand {
  std::string_view name;
  std::string_view summary;
  int (*run)(const std::vector<std::string>&);
};

constexpr Subcommand subcommands[] = {
    {"plan", "plan a walk and write its trajectories as CSV (no server needed)", gs::agent::run_plan},
    {"stand", "connect one NAO to a server and hold the standing pose", gs::agent::run_stand},
    {"trial", "run walk trials on a server and print their fitness (Eq. 19-23)", gs::agent::run_trial_command},
    {"client", "one particle of the distributed optimisation (Algorithm 3)", gs::agent::run_client},
    {"goto", "walk to a target point with the omnidirectional walk; prints time and path", gs::agent::run_goto},
    {"evaluate", "score one position of a command-objective run config again (e.g. a run's best)", gs::agent::run_evaluate},
};

void usage(std::ostream& out) {
  out << "usage: gaitswarm-agent <subcommand> [options]\n"
         "       gaitswarm-agent <subcommand> --help\n\n"
         "A simulated NAO client of the gaitswarm gait optimisation.\n\nsubcommands:\n";
  for (const auto& s : subcommands) out << "  " << std::left << std::setw(8) << s.name << s.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      usage(std::cerr);
      return 1;
    }
    const std::string_view name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
      usage(std::cout);
      return 0;
    }
    for (const auto& s : subcommands)
      if (s.name == name) return s.run(std::vector<std::string>(argv + 2, argv + argc));
    std::cerr << "gaitswarm-agent: unknown subcommand '" << name << "'\n\n";
    usage(std::cerr);
    return 1;
  } catch (const std::exception& e) {
    gs::log::get("agent")->error("{}", e.what());
    return 2;
  }
}
