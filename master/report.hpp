// What the master writes and says about a report round, in the objective's own sense
// (cluster::Sense: a walk's F maximised, a benchmark's f minimised): the fitness values of its
// records (history.jsonl, best.json, checkpoint.json) and the phrases of its log lines.
#pragma once

#include "common/cluster/sense.hpp"

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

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

/// Which swap rounds a report covers, e.g. "iterations 0-4 of 40", "iteration 40 of 40"
/// (without "of N" when the run has no iteration limit, max_iterations = 0).
[[nodiscard]] std::string iterations_text(std::int64_t first, std::int64_t last, std::int64_t max_iterations);

}  // namespace gs::master
