// The distributed master of PCLPSO (gait paper §3.3, Algorithm 1). It waits for the n swap
// programs, sends them the run's parameters, and then every report round (every P rounds of the
// swaps, and their last) collects each swarm's lBest into the ElitePool, picks gBest, empties the
// pool and sends gBest back, or tells everyone to stop when the criterion holds (iterations,
// evaluations, target fitness, wall time; see run_config.hpp for when they are checked).
//
// Files in the output folder (written after every report round, each atomically by a temporary
// file and a rename, except the history which is appended). Every fitness in them is in the
// objective's own sense, named in the record by "quantity" and "sense" (cluster::Sense): a walk's
// F, maximised, or a benchmark's f, minimised; the wire and the swarm core minimise (-F). Every
// record carries "format" (its name and version, common/formats.hpp; docs/formats.md has every
// version of each file and what converts them).
//   history.jsonl   one JSON line per report round (gaitswarm.history 3): round (1, 2, ...), iteration (the swaps'
//                   round t), quantity, sense, evaluations, out_of_range (positions not
//                   evaluated because they lay outside the search range, as CLPSO does),
//                   positions (evaluations + out_of_range: the pbests the swaps received),
//                   failed (evaluations of the round that failed: a command objective's exit
//                   status, time limit, missing fitness, dead server; counted in evaluations;
//                   the reasons are in the clients' logs), failed_total (so far),
//                   gbest_fitness, gbest_position, gbest_change (how much gBest improved in the
//                   round, >= 0 in either sense; null in round 1), lbest_fitness and
//                   lbest_position per swarm (null for a swarm that did not report),
//                   swarms_reporting, seconds (since the start of the run, over resumes),
//                   round_seconds, rate_per_minute (evaluations per minute since the last
//                   line, by the wall clock: after a resume it spans the downtime), wall_time
//                   (unix seconds of the line), master_wait_seconds (waiting for lBests),
//                   master_work_seconds (the exchange and the files), swap_wait_seconds and
//                   swap_fitness_seconds per swarm (time the swap waited for pbests, and the
//                   slowest client's objective time summed over the rounds), stop (the reason
//                   or null); gbest_measures (the objective's figures at gBest, as the swap that
//                   found it sent them, when known); for a walk run also gbest_F, the same F as
//                   gbest_fitness (the key of the first runs' history), and gbest_speed (m/s, the
//                   mean over gBest's evaluation's trials; null when unknown).
//   best.json       (gaitswarm.best 3) the best found so far: objective, names, position, quantity, sense,
//                   fitness, round, iteration, evaluations, out_of_range, failed, seed, measures
//                   (when known), and for a walk the full "gait" and "speed" (m/s or null).
//   checkpoint.json (gaitswarm.checkpoint 3) everything a resumed master needs (--resume DIR),
//                   its fitness values in the same sense; older versions are converted on read
//                   (version 1 held them minimised), a newer one is refused;
//                   for a generational algorithm also "states", each swarm's algorithm and
//                   population after the round (what its lBest carried), which a restarted swap
//                   gets back in resume with the round's gBest.
//
// NOTE (decisions): gBest is the best of the ElitePool, or the best ever found when that is
// better (a swarm lost with the best takes nothing with it; in a run without failures the two
// are the same, so the run stays bit identical to the in-process runner). A swap that has not
// reported within swap_s is logged as lost and not waited for again until it reports; the
// master goes on with the others. An lBest of the round the master already closed (a swap that
// missed the answer because the master died) is answered with that round's gBest again. On
// --resume the master reads checkpoint.json, repairs history.jsonl to end exactly at the
// checkpoint's round (no round lost, none twice; older lines rewritten in today's version) and
// continues with the next one.
#pragma once

#include "common/cluster/peers.hpp"
#include "common/cluster/sense.hpp"
#include "common/net/framed_session.hpp"
#include "common/swarm/params.hpp"
#include "common/swarm/particle.hpp"
#include "master/run_config.hpp"
#include "proto/cluster_messages.hpp"

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <spdlog/logger.h>
#include <string>
#include <vector>

namespace gs::master {

/// What the distributed master is told on its command line.
struct MasterOptions {
  std::string listen_host = "127.0.0.1";  ///< loopback by default
  unsigned short listen_port = 0;         ///< 0: any free port (see port())
  std::string out_dir;                    ///< where history.jsonl, best.json, checkpoint.json go
  std::string token;                      ///< the run token, non-empty
  std::optional<RunConfig> config;        ///< the run (unset with resume: from the checkpoint)
  bool resume = false;                    ///< continue the run of out_dir/checkpoint.json
  std::string port_file;                  ///< when set, the bound port is written there
};

/// The distributed master. Construct, then run().
class Master {
 public:
  /// Reads the checkpoint when resuming, creates the output folder, binds the listener and
  /// writes the port file. Throws std::runtime_error or std::invalid_argument naming what failed.
  explicit Master(MasterOptions options);
  ~Master();

  /// Runs the run to its end and returns 0 (2 when every swap was lost).
  int run();

  /// The port the listener is bound to.
  [[nodiscard]] unsigned short port() const { return port_; }

 private:
  struct SwapLink {
    std::shared_ptr<net::FramedSession> session;
    std::optional<proto::LBest> pending;
    std::optional<proto::LBest> last;  // the last lBest it reported
    std::int64_t evaluations = 0;
    std::int64_t out_of_range = 0;  // positions it did not evaluate (outside the search range)
    std::int64_t failed = 0;        // its evaluations that failed (counted in evaluations too)
    bool lost = false;
    std::string state;  // a generational swarm's state after its last closed lBest (empty: none)
  };

  void accept_next();
  void on_message(const std::shared_ptr<net::FramedSession>& s, int& peer_index, const proto::ClusterMessage& m);
  void on_close(net::FramedSession* s, int id, const std::string& reason);
  void run_for(double seconds);
  [[nodiscard]] std::int64_t next_report(std::int64_t after) const;
  [[nodiscard]] double elapsed() const;
  /// Where the run stands for the swarm of `link` (sent after params on every swap hello).
  [[nodiscard]] proto::Resume resume_of(const SwapLink& link) const;
  void load_checkpoint();
  void write_checkpoint(const nlohmann::json& history_line) const;
  void write_best() const;

  MasterOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  net::asio::io_context io_;
  net::tcp::acceptor acceptor_;
  net::asio::signal_set signals_;
  cluster::PeerTable peers_;  // the accepted peers (swaps or clients)
  unsigned short port_ = 0;
  bool interrupted_ = false;
  proto::Params wire_;
  [[nodiscard]] const swarm::Params& params() const { return wire_.swarm; }  // the swarm's settings
  bool walk_ = false;
  cluster::Sense sense_;  // F maximised (walks) or f minimised: every record and log line
  std::vector<SwapLink> swaps_;
  bool params_out_ = false;  // whether params go out at once on a hello
  std::int64_t collecting_ = -1;      // the swaps' round being collected
  std::int64_t last_iteration_ = -1;  // the last closed report round's iteration
  std::int64_t round_ = 0;            // report rounds closed
  std::optional<proto::GBest> last_gbest_;
  swarm::PoolEntry best_;
  proto::Measures best_measures_;  // best_'s measures (a walk's speed), when a swap sent them
  std::int64_t best_round_ = 0;
  std::int64_t best_iteration_ = 0;
  std::int64_t evaluations_ = 0;
  std::int64_t out_of_range_ = 0;  // positions not evaluated, all swarms
  std::int64_t failed_ = 0;        // failed evaluations, all swarms
  double seconds_before_ = 0.0;  // run time before a resume
  std::optional<double> last_line_wall_;  ///< unix time of the last history line (from the checkpoint after a resume)
  std::chrono::steady_clock::time_point start_;
  bool stopped_ = false;
  std::string stop_reason_;
};

}  // namespace gs::master
