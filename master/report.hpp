// What the master writes and says about a report round, in the objective's own sense
// (cluster::Sense: a walk's F maximised, a benchmark's f minimised): the fitness values of its
// records (history.jsonl, best.json, checkpoint.json) and the phrases of its log lines.
#pragma once

#include "common/cluster/sense.hpp"
#include "common/swarm/particle.hpp"
#include "proto/cluster_messages.hpp"

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gs::master {

/// The fitness of a record: `core` (the swarm core's minimised value) as `sense` reports it, or
/// null when it is not finite (no value yet).
[[nodiscard]] nlohmann::json reported(double core, const cluster::Sense& sense);

/// The core (minimised) value of a record's fitness written by reported(); null gives +inf.
[[nodiscard]] double core_of(const nlohmann::json& value, const cluster::Sense& sense);

/// Adds "quantity" ("F" or "f") and "sense" ("maximised" or "minimised") to `record`.
void name_sense(nlohmann::json& record, const cluster::Sense& sense);

/// How many positions were evaluated, e.g. "297 evaluations of 320 positions (23 out of the
/// search range, not evaluated, as in CLPSO)", or "320 evaluations" when none was skipped.
[[nodiscard]] std::string evaluations_text(std::int64_t evaluations, std::int64_t out_of_range);

/// How gBest changed in the round, from the core values before and after: "first report" when
/// there was none before, "improved by 0.25" (always positive: better in either sense), or
/// "no improvement".
[[nodiscard]] std::string change_text(double previous_core, double best_core);

/// What one report round leaves in history.jsonl: the master's state after the round and the
/// lBests it got. Values are the swarm core's (minimised); history_line reports them.
struct RoundRecord {
  int round = 0;                  ///< report rounds so far, this one included (1: the first)
  std::int64_t iteration = 0;     ///< the swap round reported (t)
  std::int64_t evaluations = 0;   ///< fitness values computed over all swarms so far
  std::int64_t out_of_range = 0;  ///< positions not evaluated (outside the search range) so far
  std::int64_t failed = 0;        ///< evaluations that failed in this round
  std::int64_t failed_total = 0;  ///< ... and so far
  swarm::PoolEntry best;          ///< gBest after the round
  proto::Measures best_measures;  ///< its measures (a walk's speed, m/s), when known
  /// gBest's value before the round (+inf: this is the first report)
  double previous_best = std::numeric_limits<double>::infinity();
  std::vector<const proto::LBest*> lbests;  ///< per swarm, its lBest of the round (nullptr: none came)
  double seconds = 0.0;           ///< since the run started (its first start after a resume), s
  double round_seconds = 0.0;     ///< the round at the master: waiting plus work, s
  double wait_seconds = 0.0;      ///< waiting for the lBests, s
  double work_seconds = 0.0;      ///< the master's own work on the round, files included, s
  double rate_per_minute = 0.0;   ///< evaluations a minute since the last line (rate_per_minute)
  double wall_time = 0.0;         ///< the system clock at the line, s since the epoch
  std::optional<std::string> stop;  ///< why the run stops after this round (none: it goes on)
};

/// The history line of a round, in `sense`: format (gaitswarm.history, its current version;
/// common/formats.hpp), round, iteration, quantity, sense, evaluations,
/// out_of_range, positions, failed, failed_total, gbest_fitness (and gbest_F for a walk),
/// gbest_position, gbest_change (previous minus best in core values, positive when better;
/// null on the first report), lbest_fitness, lbest_position, swap_wait_seconds,
/// swap_fitness_seconds (per swarm, null for one that did not report), swarms_reporting,
/// seconds, round_seconds, master_wait_seconds, master_work_seconds, rate_per_minute,
/// wall_time, stop (null while the run goes on); gbest_measures when gBest's are known, and for a
/// walk gbest_speed (m/s, null when unknown).
[[nodiscard]] nlohmann::json history_line(const RoundRecord& record, const cluster::Sense& sense, bool walk);

/// A walk's speed among `measures` ("speed", m/s), if there.
[[nodiscard]] std::optional<double> speed_of(const proto::Measures& measures);

/// " (0.823 m/s)" when `measures` hold a speed, else "": what a log line adds after gBest's F.
[[nodiscard]] std::string speed_text(const proto::Measures& measures);

/// The measures of `position` among the round's lBests (the first that carries some), or none.
[[nodiscard]] proto::Measures measures_at(const std::vector<const proto::LBest*>& lbests,
                                          const std::vector<double>& position);

/// Evaluations a minute: `evaluations` computed in `period_s` seconds (0 when the period is not positive).
[[nodiscard]] double rate_per_minute(std::int64_t evaluations, double period_s);

/// Which swap rounds a report covers, e.g. "iterations 0-4 of 40", "iteration 40 of 40"
/// (without "of N" when the run has no iteration limit, max_iterations = 0).
[[nodiscard]] std::string iterations_text(std::int64_t first, std::int64_t last, std::int64_t max_iterations);

}  // namespace gs::master
