// Runs gaitswarm-sim's network server until SIGINT, SIGTERM or a trainer's (killsim).
#pragma once

#include "sim_server/net/server.hpp"

namespace gs::simnet {

/// Serves `model` with the given options on the calling thread; returns the exit code.
/// Throws std::runtime_error when a port cannot be bound.
int serve(const sim::SimModel& model, const sim::WorldOptions& world, const ServerOptions& options);

}  // namespace gs::simnet
