// Runs gaitswarm-sim's network server until SIGINT, SIGTERM or a trainer's (killsim).
#pragma once

#include <string>

#include "sim_server/net/server.hpp"

namespace gs::sim {

/// Serves `model` with the given options on the calling thread; returns the exit code. When
/// `port_file` is not empty, the bound agent and monitor ports are written there (one line,
/// "AGENT MONITOR") once both listen, so scripts can ask for port 0. Throws std::runtime_error
/// when a port cannot be bound or the file cannot be written.
int serve(const physics::SimModel& model, const physics::WorldOptions& world, const net::ServerOptions& options,
          const std::string& port_file = "");

}  // namespace gs::sim
