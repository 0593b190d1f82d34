// A synthetic objective of fixed cost, for measuring what the cluster itself costs: the name
// "sleep:50ms" (units ms, s or us; optionally ":BENCHMARK" after it, sphere by default) stands
// for an objective that waits that long in every evaluation and then returns the benchmark's
// value. Its search ranges are the benchmark's, so the master, the swaps and the clients run the
// same particles as on the bare benchmark; only the wall time of an evaluation is fixed.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace gs::cluster {

/// What a "sleep:" objective name says.
struct FixedCost {
  std::chrono::microseconds cost{0};   ///< the wait in every evaluation
  std::string benchmark = "sphere";    ///< the function whose value and ranges it has
};

/// The fixed cost named by `objective`, or nothing when the name does not start with "sleep:".
/// Throws std::invalid_argument naming the objective when it starts with "sleep:" but its cost is
/// not a number with a unit ms, s or us, is negative, or is over one hour.
[[nodiscard]] std::optional<FixedCost> parse_fixed_cost(std::string_view objective);

/// The benchmark whose ranges and values `objective` has: the part after the cost for a "sleep:"
/// name, else `objective` itself.
[[nodiscard]] std::string benchmark_of(std::string_view objective);

}  // namespace gs::cluster
