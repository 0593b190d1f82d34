// The client of Algorithm 3 (gait paper §3.3): one particle. It joins its swap, receives the
// run's parameters, initialises its position and velocity (gs::swarm::Particle, from the run
// seed, so it is the same particle as in the in-process runner), and then repeats: evaluate
// (unless out of the search range), update pbest, send it, receive the LocalPool, find lBest
// and move. The transport is a blocking link with deadlines; the objective is a callback.
//
// NOTE: a client that loses its swap (closed link, silence past the deadline) reconnects with
// its index for up to ClientOptions::reconnect_seconds and rejoins: the swap's welcome gives it
// the pbest it holds and the current LocalPool, and Particle::rejoin continues from there. A
// client started again with the same --client index does the same.
// NOTE: when several LocalPools are waiting (a client that fell behind), the client steps with
// the newest only, so it catches up in one move.
// A client of a generational algorithm (CMA-ES, xNES, SaDE, generational PSO, run by the swap)
// holds no particle: it evaluates every evaluate message the swap sends and answers each with
// its fitness, so a rejoin needs nothing but the welcome.
#pragma once

#include "common/cluster/evaluation_failed.hpp"
#include "common/cluster/sense.hpp"
#include "common/swarm/params.hpp"
#include "proto/cluster_messages.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

namespace gs::cluster {

/// The fitness of one position, minimised (for a walk: -F; see sense.hpp). An objective whose
/// evaluation can fail without a bug (an external command: exit status, time limit, no number)
/// throws EvaluationFailed; anything else it throws ends the client.
using Objective = std::function<double(std::span<const double>)>;

/// Builds the objective of a run from its parameters (objective name, dimension names,
/// objective_config); called once, when the first welcome arrives. It may throw to refuse.
using ObjectiveFactory = std::function<Objective(const proto::Params&)>;

/// The measures of the objective's last successful evaluation (proto::Measures: a walk's speed and
/// falls), asked right after it returned; the client sends them with the pbest they belong to (or
/// with the fitness, for a generational swarm). May be empty: then none are sent.
using MeasuresOf = std::function<proto::Measures()>;

/// Where the client connects and how long it waits.
struct ClientOptions {
  std::string host = "127.0.0.1";  ///< the swap's address
  unsigned short port = 0;
  int client_id = -1;              ///< the index in the swarm; -1: the swap assigns one
  std::string token;               ///< the run token (non-empty)
  double connect_seconds = 5.0;    ///< deadline of one connection attempt, s
  double wait_seconds = 900.0;     ///< deadline for the welcome and for each LocalPool, s
  double reconnect_seconds = 60.0; ///< how long a lost swap is tried again, s (0: never)
};

/// What a client did.
struct ClientResult {
  int swarm_id = 0;
  int client_id = 0;
  std::int64_t evaluations = 0;  ///< objective calls made by this process
  std::int64_t rounds = 0;       ///< pbests (or, for a generational algorithm, fitness values) sent
  double best_fitness = 0.0;     ///< the particle's pbest at the end, or the best value it computed (minimised, the core's value)
  std::string objective;         ///< the run's objective
  Sense sense;                   ///< the run's sense (sense.report(best_fitness) is in it)
  std::int64_t failed = 0;       ///< evaluations that failed (EvaluationFailed)
  std::string stop_reason;       ///< the swap's stop reason
  int rejoins = 0;               ///< times it rejoined after losing the swap
};

/// Runs the client until the swap says stop. Logs to the "client" logger (one line per
/// connection event, never per round at info), fitness values in the objective's sense (F or f). Throws std::runtime_error when the swap refuses
/// it (an error message) or cannot be reached again within reconnect_seconds, and whatever the
/// objective factory or objective throws.
ClientResult run_client(const ClientOptions& options, const ObjectiveFactory& make_objective,
                        const MeasuresOf& measures_of = {});

/// The objective factory of the CLPSO benchmark functions: the objective named in the params,
/// in as many dimensions as the params have; objective_config may hold "rotation_seed". A
/// "sleep:COST[:BENCHMARK]" name (common/cluster/fixed_cost.hpp) waits COST in every evaluation.
/// The factory throws std::invalid_argument for an unknown name.
[[nodiscard]] ObjectiveFactory benchmark_objective_factory();

}  // namespace gs::cluster
