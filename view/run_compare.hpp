// gaitswarm-view --run A --run B ...: runs side by side. Each run folder is followed as one run
// is (run_watch.hpp); the page gets their gBest curves for one plot (x: evaluations or wall
// time), gBest at the budget every run reached, and the keys in which their configs differ
// (run_config.json, as experiment.sh keeps it, or input_config.json, as scripts/run.sh does).
//
// A folder whose files this view cannot read is named with the reason instead of a curve: a
// history.jsonl without "quantity" and "sense" was written before the history's fitness took its
// objective's own sense (results/walk_fast/, issue 25), so the sign of its values is not known.
//
// The pure parts (config_differences, merge_curves) are free functions, tested on their own.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "view/run_watch.hpp"

namespace gs::view {

/// A config as flat keys: objects joined with ".", array items by index ("parameters.3.upper"),
/// except arrays of objects that each have a string "name", which are keyed by it
/// ("parameters.Hsw.upper"). Values are the leaves (numbers, strings, booleans, null, and empty
/// objects or arrays).
[[nodiscard]] std::map<std::string, nlohmann::json> flatten_config(const nlohmann::json& config);

/// One key whose value is not the same in every config.
struct ConfigDifference {
  std::string key;
  std::vector<std::optional<nlohmann::json>> values;  ///< one per config; nullopt: the key is absent there
};

/// The keys that differ among `configs` (nullopt: that run has no config; it takes part in no
/// comparison), sorted by key. Numbers compare by value (1 and 1.0 are the same).
[[nodiscard]] std::vector<ConfigDifference> config_differences(const std::vector<std::optional<nlohmann::json>>& configs);

/// One run's curve: (x, gBest) points in the order x grows.
using Curve = std::vector<std::pair<double, double>>;

/// Several curves on one x axis.
struct MergedCurves {
  std::vector<double> x;                           ///< every x of any curve, sorted, without repeats
  std::vector<std::vector<std::optional<double>>> y;  ///< per curve, per x: its latest value at or before x (nullopt before its first point)
  /// The largest x every non-empty curve reached (the smallest of their last x), or nullopt when
  /// no curve has a point; `at_common[i]` curve i's value there.
  std::optional<double> common_x;
  std::vector<std::optional<double>> at_common;
};

/// Merges `curves` onto the union of their x (a step curve: a value holds until the next point).
[[nodiscard]] MergedCurves merge_curves(const std::vector<Curve>& curves);

/// Why a run folder cannot be shown ("" when it can): a missing history.jsonl, one in a format
/// older than the view reads, or lines that do not parse.
[[nodiscard]] std::string run_problem(const std::filesystem::path& dir, const RunState& state);

/// The run folders being compared.
class RunCompare {
 public:
  /// Follows every folder of `dirs` (at least two).
  explicit RunCompare(const std::vector<std::filesystem::path>& dirs);

  /// Reads what the folders added; true when anything changed.
  bool poll();

  /// The compare frame (see view/frames.hpp).
  [[nodiscard]] std::string frame() const;

 private:
  struct Run {
    RunWatcher watcher;
    std::string label;
    std::optional<nlohmann::json> config;
    std::string config_file;  ///< the file it came from, or why there is none
    std::string problem;
  };
  std::vector<Run> runs_;
};

}  // namespace gs::view
