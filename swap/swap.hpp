// The swap program of PCLPSO (gait paper §3.3, Algorithm 2): one per swarm. It gets the run's
// parameters from the master and relays them to its k clients (in their welcome); every round
// it gathers the k pbests into the LocalPool; every P rounds (and at the last one) it sends
// lBest to the master (with its counts of evaluations and of positions not evaluated because
// they lay outside the search range) and waits for gBest (or stop), and when is_migration_round
// says so it replaces a LocalPool entry drawn from its swap stream (one swap_rng(seed, swarm) for
// the whole run) with gBest; then it sends the LocalPool to every client. Rounds follow
// common/swarm/runner.hpp exactly: round t = 0 is the initial evaluation, d = t + 1.
//
// Robustness (NOTE: decisions of this program):
// - Every wait has a deadline (the run's timeouts). A client that has not delivered its pbest
//   of round t within client_s is logged and marked lagging: the round goes on with the pbest
//   held for it, and later rounds do not wait for it until it delivers again. A late pbest (of
//   an earlier round) is kept when it is better than the held one; its evaluation counts.
// - A client that disconnects keeps its held pbest in the pool. A client that connects with the
//   same index (or asks for -1 and gets the lowest free one) is welcomed with the current round,
//   the pbest held for it and the last LocalPool sent, and rejoins (Particle::rejoin).
// - A client slot nobody ever filled holds the particle's initial position with fitness +inf,
//   the same as an unevaluated particle of the in-process runner.
// - The master link is used only at report rounds. When it fails, the swap reconnects with
//   backoff for up to master_s, says hello again, takes the params (checked against its own) and
//   sends its pending lBest again; a resumed master answers it.
// - A swap started while the run is past round 0 (a restarted one: the master's resume says
//   where the run stands) joins at that round with the swarm's counts so far. It welcomes its
//   clients with resync; each sends the pbest it holds (a client that restarted too: its initial
//   position), those rebuild the pool, and the local_pool of that round goes out. Clients that do
//   not answer within client_s keep their initial positions in the pool. The swap stream starts
//   again, so later migrants may take other slots than in an uninterrupted run.
// - A peer with a wrong token, a message that does not parse, or a message of the wrong type for
//   its state (anything but hello first, anything but its own pbest after) is logged with the
//   peer and the reason and closed; nothing of the swarm's state changes.
//
// A generational algorithm (CMA-ES, xNES, SaDE, generational PSO: params.algorithm; the rounds
// are in generations.cpp) runs here, in the swap: every round it asks the algorithm
// (swarm::Generational) for the generation, sends individual j to client j (evaluate), gathers
// the fitness values and tells the algorithm; its clients hold nothing. Reports and migration
// are as above, with the swarm's best as lBest and best-individual migration (accept_migrant);
// the lBest carries the algorithm's state, which the master keeps in its checkpoint.
// NOTE (decisions of this program for the generational rounds):
// - Out-of-range individuals (CMA-ES or xNES without force_bounds) are not sent: they count as
//   out of range and the algorithm is told they were not evaluated.
// - When no fitness has come for client_s, the clients holding undelivered individuals are
//   marked lagging and those individuals are sent to idle clients (the work goes back in the
//   queue); a client that left gives its individual back at once. When no client can take them,
//   the round ends with them told as not evaluated (and counted nowhere, as CLPSO's missed pbests).
//   A late value of the current round is still taken; one of an earlier round counts as an
//   evaluation only.
// - A swap restarted mid-run takes the state of the master's last closed round from resume (and
//   that round's gBest on a migration round) and runs again from the round after it: the rounds
//   it had done since are done again, with the same positions, so the run stays bit identical on
//   a deterministic objective. Without a state (it never reported) it starts its algorithm afresh.
#pragma once

#include "common/cluster/peers.hpp"
#include "common/cluster/sense.hpp"
#include "common/net/framed_session.hpp"
#include "common/swarm/params.hpp"
#include "common/swarm/generational.hpp"
#include "common/swarm/particle.hpp"
#include "common/swarm/rng.hpp"
#include "proto/cluster_messages.hpp"

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <spdlog/logger.h>
#include <string>
#include <vector>

namespace gs::net {
class BlockingClient;
}

namespace gs::swap {

/// What the swap program is told on its command line.
struct SwapOptions {
  std::string master_host = "127.0.0.1";
  unsigned short master_port = 0;
  std::string listen_host = "127.0.0.1";  ///< loopback by default
  unsigned short listen_port = 0;         ///< 0: any free port (see port())
  int swarm_id = 0;
  std::string token;                      ///< the run token, non-empty
  double master_timeout_s = 600.0;        ///< deadline for the first params from the master, s
  std::string port_file;                  ///< when set, the bound port is written there
};

/// One swap program. Construct, then run().
class Swap {
 public:
  /// Binds the listening socket (throws std::runtime_error naming the address when it cannot)
  /// and writes the port file.
  explicit Swap(SwapOptions options);
  ~Swap();

  /// Runs the whole swarm: connects to the master, serves the clients round by round, and
  /// returns 0 when the master says stop. Throws std::runtime_error when the master refuses the
  /// swap or cannot be reached within its deadline.
  int run();

  /// The port the listener is bound to.
  [[nodiscard]] unsigned short port() const { return port_; }

 private:
  struct Slot {
    std::shared_ptr<net::FramedSession> session;
    std::int64_t delivered = -1;  // the last round whose pbest came in
    bool lagging = false;
    int item = -1;                // generational: the individual of this round it evaluates (-1: idle)
  };

  // generational: one individual of the round's generation
  struct Item {
    std::vector<double> position;
    std::optional<double> value;  // its fitness once delivered (nullopt: not evaluated)
    bool done = false;
  };

  void accept_next();
  void on_message(const std::shared_ptr<net::FramedSession>& s, int& peer_index, const proto::ClusterMessage& m);
  void on_close(net::FramedSession* s, int index, const std::string& reason);
  void welcome(const std::shared_ptr<net::FramedSession>& s, int index);
  void wait_for_joins();
  void gather();
  void gather_held();
  [[nodiscard]] int delivered(std::int64_t round, bool wait_for_lagging, bool& all) const;
  proto::ClusterBody exchange(const proto::LBest& lbest);
  void connect_master(double deadline_s);
  proto::ClusterMessage receive_master(double seconds, std::size_t dimension);
  void serve_for(double seconds);
  int run_rounds();
  void finish(const std::string& reason);
  void run_for(double seconds);
  bool report_round(const swarm::PoolEntry& lbest, std::string state, std::optional<proto::GBest>& gbest);
  // generational rounds (generations.cpp)
  int run_generations();
  void start_generation();
  int dispatch();
  void gather_generation();
  void on_fitness(const std::shared_ptr<net::FramedSession>& s, int index, const proto::Fitness& f);
  void release(int index);

  SwapOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  net::asio::io_context io_;
  net::tcp::acceptor acceptor_;
  net::asio::signal_set signals_;
  cluster::PeerTable peers_;  // the accepted peers (swaps or clients)
  unsigned short port_ = 0;
  bool interrupted_ = false;
  std::unique_ptr<net::BlockingClient> master_;
  std::optional<proto::Params> wire_;
  std::optional<proto::Resume> resume_;  // where the run stood when this swap first met the master
  bool started_ = false;                 // the rounds have begun (later resumes are ignored)
  bool resyncing_ = false;               // gathering the clients' held pbests (a restarted swap)
  // the swarm's settings: the params message's, once the master sent them
  [[nodiscard]] const swarm::Params& params() const { return wire_->swarm; }
  std::vector<Slot> slots_;
  swarm::LocalPool pool_;       // the pbests held, being updated in the current round
  swarm::LocalPool sent_pool_;  // the LocalPool last sent to the clients
  // the objective's measures by position (pbests and fitness values that carried some), for the
  // lbest's; after each round only those of the pool and of the lbest are kept
  std::map<std::vector<double>, proto::Measures> measures_;
  void remember_measures(const std::vector<double>& position, const proto::Measures& measures);
  std::int64_t round_ = 0;
  std::int64_t evaluations_ = 0;
  std::int64_t out_of_range_ = 0;  // pbests of positions outside the search range (not evaluated)
  std::int64_t failed_ = 0;        // evaluations that failed (PBest::failure), counted in evaluations_ too
  cluster::Sense sense_;           // how the logs speak of the objective (F or f)
  double round_fitness_s_ = 0.0;  // the slowest client's objective time this round
  double period_wait_s_ = 0.0;
  double period_fitness_s_ = 0.0;
  bool stopped_ = false;
  std::string stop_reason_;
  std::unique_ptr<swarm::Generational> generation_;  // a generational swarm's algorithm
  std::vector<Item> items_;                          // the round's generation
  std::deque<int> pending_;                          // its individuals no client is evaluating
  std::chrono::steady_clock::time_point last_value_;  // when the last fitness value came
};

}  // namespace gs::swap
