// The cluster's messages between master, swap and clients (PCLPSO, Algorithms 1-3 of the paper),
// as JSON objects framed with the same 4-byte length prefix as the rcssserver3d ports
// (proto/framing.hpp). Every object carries "type" (the message kind), "version" and "token".
//
// Example: {"type":"pbest","version":2,"token":"s3cret","client":4,"iteration":12,
//           "position":[0.1,0.2],"fitness":-3.5,"evaluated":true,"seconds":0.8}
//
// Conversation (common/cluster/README of the design, kept here because the messages are it):
//   swap -> master  hello{role swap, swarm s}; master -> swap params (after all n swaps came, or
//                   at once on a resumed master) and resume{iteration, evaluations, out_of_range}
//                   (where the run stands for swarm s: 0 at the start); swap -> master lbest{round t}
//                   every P rounds and at the last round; master -> swap gbest{round t} or stop.
//                   A swap that starts while the run is past round 0 (it was restarted) joins at
//                   resume.iteration: it welcomes its clients with resync, they send the pbests
//                   they hold (pbest{held}), and those rebuild its pool.
//   client -> swap  hello{role client, swarm s, client j or -1: assign}; swap -> client welcome
//                   {swarm, client, iteration, params, pbest, pool}; client -> swap pbest{t};
//                   swap -> client local_pool{iteration t + 1} (the pool to step with) or stop.
//   A generational algorithm (params.algorithm cmaes, xnes, sade, pso_gen) runs in the swap, one
//   generation per round: its welcome carries no pbest or pool; swap -> client evaluate{t, index,
//   position} (one individual of generation t; again to another client when its first one goes
//   silent); client -> swap fitness{t, index, value}. Its lbest carries the swarm's state (the
//   pagmo algorithm and population) for the master's checkpoint, and a restarted swap gets it back
//   in resume{state, gbest} with the gBest of the last closed round.
//
// Versions: 1, CLPSO and PSO only; 2 adds the generational algorithms (algorithm_config,
// evaluate, fitness, lbest.state, resume.state and resume.gbest). A peer of another version is
// refused with both numbers.
//
// Optional on the wire in version 2 (older peers leave them out): pbest, lbest and fitness carry
// "measures", figures of the objective at that position besides its fitness (a walk's "speed" in
// m/s and "falls"), so that the master can say what its gBest does and not only its F.
//
// NOTE: +inf (a pbest never evaluated yet) cannot be written in JSON; a fitness of +inf goes on
// the wire as null and null reads back as +inf ("not yet"). NaN and -inf are refused.
// NOTE: every double is written with the shortest text that reads back to the same bits, so a
// distributed run reproduces the in-process one bit for bit.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/swarm/params.hpp"
#include "proto/result.hpp"

namespace gs::proto {

/// The cluster protocol version this code speaks.
inline constexpr int kClusterProtocolVersion = 2;

/// Who a process is.
enum class Role { master, swap, client };

/// First message on every link: who is speaking. "hello".
struct Hello {
  Role role = Role::client;
  int swarm_id = 0;   ///< the swarm a swap serves or a client belongs to (0 for the master)
  /// The client's number within its swarm (0 for master and swap); -1: a client asking the
  /// swap to assign the lowest free index.
  int client_id = 0;
  bool operator==(const Hello&) const = default;
};

/// The run's parameters, master -> swap -> client. "params". The optimizer's settings are the
/// swarm core's own struct (one set of defaults, one validator: swarm::validate); around them
/// what only a distributed run has.
///
/// Wire keys of `swarm` (the older names kept): n (swarms), k (particles), P (migration_period),
/// m (refresh_gap), w0, w1, c1, c2, dimensions (names: required on the wire, one per dimension),
/// lower, upper, seed, stop {max_iterations, max_evaluations, target_fitness (absent: none)},
/// and, each optional with swarm::Params's default, algorithm, algorithm_config, pc_formula,
/// reset_on_improvement, tournament_excludes_self, adopt_migrant, vmax_fraction, init_lower,
/// init_upper.
struct Params {
  swarm::Params swarm;                 ///< the optimizer: what the in-process runner takes too
  std::optional<double> wall_seconds;  ///< stop.wall_seconds: > 0, the run's wall-clock budget
  std::string objective;               ///< e.g. "walk_forward", "sphere"; non-empty
  /// The objective's own settings as the text of one JSON object (e.g. the walk's base gait
  /// and trial settings), passed to the clients untouched; "{}" when there are none.
  std::string objective_config = "{}";
  double client_timeout_s = 120.0;  ///< > 0, how long a swap waits for a client's pbest, s
  double swap_timeout_s = 300.0;    ///< > 0, how long the master waits for a swap's lbest, s
  double master_timeout_s = 600.0;  ///< > 0, how long a swap waits for (or retries) the master, s
  bool operator==(const Params&) const = default;
};

/// Figures of an objective at one position besides its fitness, by name (a walk: "speed", m/s, the
/// mean over the evaluation's trials; "falls", trials that fell). SI units; finite values; at most
/// kMaxMeasures names of 1 to 32 characters. Empty when the objective has none or they are unknown.
using Measures = std::map<std::string, double>;
inline constexpr std::size_t kMaxMeasures = 16;

/// A client's personal best after round `iteration`, client -> swap. "pbest".
struct PBest {
  int client_id = 0;
  int iteration = 0;
  std::vector<double> position;
  double fitness = 0.0;    ///< +inf (null on the wire) until a first finite value
  bool evaluated = true;   ///< whether the particle was evaluated this round (out of range: no)
  double seconds = 0.0;    ///< >= 0, time spent in the objective this round, s
  /// The pbest the client held, sent again (no evaluation) to a restarted swap that welcomed it
  /// with resync; `iteration` is the round before the welcome's. Optional on the wire (false).
  bool held = false;
  /// Why this round's evaluation failed (a command objective's exit status, time limit, missing
  /// or garbled fitness, dead server: "exit", "timeout", "no_fitness", "server", ...); empty when
  /// it did not. A failed evaluation counts as evaluated and leaves the pbest as it was.
  /// Optional on the wire (empty).
  std::string failure = {};
  /// The objective's measures at `position` (the evaluation that made it the pbest); empty when
  /// unknown (an adopted migrant, an objective without measures). Optional on the wire (empty).
  Measures measures = {};
  bool operator==(const PBest&) const = default;
};

/// One position and its fitness.
struct PoolEntry {
  std::vector<double> position;
  double fitness = 0.0;
  bool operator==(const PoolEntry&) const = default;
};

/// A swarm's pool of personal bests, swap -> clients. "local_pool".
struct LocalPool {
  int iteration = 0;
  std::vector<PoolEntry> entries;
  bool operator==(const LocalPool&) const = default;
};

/// A swarm's best after round `round` (t, 0 = the initial evaluation), swap -> master. "lbest".
struct LBest {
  int swarm_id = 0;
  int round = 0;
  std::vector<double> position;
  double fitness = 0.0;
  std::int64_t evaluations = 0;  ///< >= 0, fitness values computed in this swarm so far
  double wait_seconds = 0.0;     ///< >= 0, swap time waiting for pbests since the last report, s
  double fitness_seconds = 0.0;  ///< >= 0, sum over those rounds of the slowest client's objective time, s
  /// >= 0, positions of this swarm so far that were not evaluated because they lay outside the
  /// search range (CLPSO does not evaluate them); evaluations + out_of_range = pbests delivered.
  /// Optional on the wire (default 0).
  std::int64_t out_of_range = 0;
  /// >= 0, evaluations of this swarm so far that failed (PBest::failure); they are counted in
  /// `evaluations` too. Optional on the wire (default 0).
  std::int64_t failed = 0;
  /// A generational swarm's whole state after round `round` (Generational::save's text), for
  /// the master's checkpoint; empty for CLPSO and PSO (then absent on the wire).
  std::string state{};
  /// The measures of `position`, when the swap knows them (Measures). Optional on the wire (empty).
  Measures measures = {};
  bool operator==(const LBest&) const = default;
};

/// The best of all swarms, master -> swaps. "gbest".
struct GBest {
  int round = 0;
  std::vector<double> position;
  double fitness = 0.0;
  bool operator==(const GBest&) const = default;
};

/// The run is over. "stop".
struct Stop {
  std::string reason;
  bool operator==(const Stop&) const = default;
};

/// I am alive. "heartbeat".
struct Heartbeat {
  bool operator==(const Heartbeat&) const = default;
};

/// Something went wrong on the sender's side. "error".
struct ErrorMessage {
  std::string reason;
  bool operator==(const ErrorMessage&) const = default;
};

/// The swap's answer to a client's hello, swap -> client. "welcome". A client with
/// iteration 0 starts afresh; with iteration t > 0 it rejoins a running swarm: it takes `pbest`
/// (the pbest the swap holds for it, Particle::rejoin), steps once with `pool` (the LocalPool
/// of round t - 1) at move t and sends its pbest of round t. With `resync` (a swap restarted
/// mid-run, which holds no pbests) there is no pbest or pool: the client sends the pbest it
/// holds (pbest{held, iteration t - 1}; a client without one, its initial position) and steps
/// with the local_pool{t} that follows. A generational algorithm's welcome has neither (and no
/// resync): its client only evaluates the evaluate messages that follow.
struct Welcome {
  int swarm_id = 0;
  int client_id = 0;        ///< the index the client is (assigned when it asked for -1)
  int iteration = 0;        ///< the round the client delivers next
  Params params;            ///< the run's parameters
  std::optional<PoolEntry> pbest;  ///< the held pbest (rejoin only)
  std::vector<PoolEntry> pool;     ///< the LocalPool to step with (rejoin only)
  bool resync = false;             ///< the swap holds no pbests: send yours (optional on the wire)
  bool operator==(const Welcome&) const = default;
};

/// Where the run stands for one swarm, master -> swap right after params. "resume".
struct Resume {
  int iteration = 0;              ///< the round the swarm runs next (0: the run starts)
  std::int64_t evaluations = 0;   ///< >= 0, the swarm's evaluations so far (its last lbest's)
  std::int64_t out_of_range = 0;  ///< >= 0, and its positions not evaluated so far
  std::int64_t failed = 0;        ///< >= 0, and its failed evaluations so far (optional on the wire)
  /// A generational swarm's state after round iteration - 1 (its last closed lbest's), empty
  /// when there is none; optional on the wire.
  std::string state{};
  /// The gBest the master sent after round iteration - 1 (a generational swarm takes it in on a
  /// migration round); optional on the wire.
  std::optional<PoolEntry> gbest{};
  bool operator==(const Resume&) const = default;
};

/// One individual of generation `iteration` for a client to evaluate, swap -> client (a
/// generational algorithm). "evaluate".
struct Evaluate {
  int iteration = 0;
  int index = 0;  ///< >= 0, the individual's place in the generation
  std::vector<double> position;
  bool operator==(const Evaluate&) const = default;
};

/// The objective's value (minimised) at an evaluate's position, client -> swap. "fitness".
struct Fitness {
  int client_id = 0;
  int iteration = 0;
  int index = 0;
  double fitness = 0.0;   ///< finite, or +inf (null on the wire)
  double seconds = 0.0;   ///< >= 0, time spent in the objective, s
  /// Why the evaluation failed (as PBest::failure: "exit", "timeout", "no_fitness", ...; then
  /// `fitness` is +inf, the worst value); empty when it did not. Optional on the wire (empty).
  std::string failure = {};
  /// The objective's measures at the position (Measures). Optional on the wire (empty).
  Measures measures = {};
  bool operator==(const Fitness&) const = default;
};

using ClusterBody = std::variant<Hello, Params, PBest, LocalPool, LBest, GBest, Stop, Heartbeat, ErrorMessage, Welcome,
                                 Resume, Evaluate, Fitness>;

/// One cluster message: the envelope fields every message carries plus its body.
struct ClusterMessage {
  int version = kClusterProtocolVersion;
  std::string token;  ///< the shared run token; receivers compare it with their own
  ClusterBody body;
  bool operator==(const ClusterMessage&) const = default;
};

/// The "type" string of a body: "hello", "params", "pbest", "local_pool", "lbest", "gbest",
/// "stop", "heartbeat", "error", "welcome", "resume", "evaluate", "fitness".
[[nodiscard]] std::string_view cluster_type(const ClusterBody& body);

/// Checks a message as a receiver would (see parse_cluster_message).
/// @param dimension when non-zero, the number of coordinates every position must have.
/// @returns nothing when valid, else an Error naming the field and the bad value.
[[nodiscard]] std::optional<Error> validate(const ClusterMessage& message, std::size_t dimension = 0);

/// Writes the message as one line of JSON. Throws std::invalid_argument with validate's message
/// when the message is not valid (e.g. a NaN fitness cannot be written as JSON).
[[nodiscard]] std::string to_json(const ClusterMessage& message);

/// Reads a message from JSON text and validates it. Never throws on bad input.
/// @param dimension when non-zero, the number of coordinates every position must have.
/// @returns the message, or an Error naming the field and the value found: not JSON (with the
///          byte offset), missing field, wrong type, unknown "type", version mismatch, non-finite
///          or null fitness, dimension mismatch, bounds out of order, ...
[[nodiscard]] Result<ClusterMessage> parse_cluster_message(std::string_view json_text, std::size_t dimension = 0);

}  // namespace gs::proto
