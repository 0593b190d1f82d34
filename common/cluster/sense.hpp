// The sense in which a run speaks of its objective, one per objective: a walk reports the walk
// fitness F of the gait paper (Eq. 23), maximised; a benchmark function reports f, minimised; a
// command objective (an external program's fitness) reports "fitness" in the sense its
// objective_config names.
// The swarm core always minimises, so a walk hands it -F (the client's objective, the pool
// entries, the wire messages); every record a person reads (history.jsonl, best.json, the
// checkpoint, log lines) converts back with report() and names the quantity and its sense.
#pragma once

#include <string>
#include <string_view>

#include "proto/cluster_messages.hpp"

namespace gs::cluster {

/// How a run reports its objective.
struct Sense {
  std::string quantity = "f";  ///< "F" (a walk) or "f" (a benchmark function)
  bool maximised = false;      ///< true for F: larger is better

  /// The reported value of a minimised core value `core` (-core when maximised). Its own
  /// inverse: report(report(x)) == x, so it also turns a reported value back into a core one.
  [[nodiscard]] double report(double core) const { return maximised ? -core : core; }

  /// "maximised" or "minimised".
  [[nodiscard]] std::string_view word() const { return maximised ? "maximised" : "minimised"; }
};

/// Whether `objective` names a walk objective: any name starting with "walk".
[[nodiscard]] inline bool is_walk_objective(std::string_view objective) { return objective.starts_with("walk"); }

/// The sense of `objective`: F, maximised, for a walk objective; f, minimised, otherwise.
[[nodiscard]] inline Sense sense_of(std::string_view objective) {
  return is_walk_objective(objective) ? Sense{"F", true} : Sense{"f", false};
}

/// The sense of a run: for the objective "command" the one its objective_config names
/// ("sense": "maximised" | "minimised", default maximised; quantity "fitness"), else
/// sense_of(objective). Throws std::invalid_argument naming objective_config.sense when it is
/// neither.
[[nodiscard]] Sense sense_of(const proto::Params& params);

}  // namespace gs::cluster
