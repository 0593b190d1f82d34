// The subcommands of gaitswarm-agent. Each takes the arguments after its name and returns the
// process exit code (0 on success, 1 on a usage error, 2 on a failure while running).
#pragma once

#include <string>
#include <vector>

namespace gs::agent {

/// `gaitswarm-agent plan ...`: writes a planned walk as CSV (agent/cli_plan.cpp).
int run_plan(const std::vector<std::string>& args);

/// `gaitswarm-agent stand ...`: connects and holds the standing pose (agent/cli_trial.cpp).
int run_stand(const std::vector<std::string>& args);

/// `gaitswarm-agent trial ...`: runs walk trials and prints their fitness (agent/cli_trial.cpp).
int run_trial_command(const std::vector<std::string>& args);

/// `gaitswarm-agent client ...`: one particle of the distributed run (agent/cli_client.cpp).
int run_client(const std::vector<std::string>& args);

/// `gaitswarm-agent goto ...`: walks to a target point, prints time and path (agent/cli_goto.cpp).
int run_goto(const std::vector<std::string>& args);

/// `gaitswarm-agent evaluate ...`: scores one position of a command-objective run config again
/// (agent/cli_evaluate.cpp).
int run_evaluate(const std::vector<std::string>& args);

}  // namespace gs::agent
