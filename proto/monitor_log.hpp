// Monitor logs as rcssserver3d writes them (sparkmonitor.log, with `$recordLogfile = true` in its
// rcssserver3d.rb): one server -> monitor message per line, without the length prefix, every
// `$monitorLoggerStep` seconds of simulation time (0.2 s by default). As the real server's
// MonitorLogger does, a line is a full state (environment header with every field, RSG) when the
// scene's shape changed (a robot joined or left) or more than 3 s passed since the last full
// line, and an update (short header, RDS) otherwise. RoboViz and SimSpark's log player read
// such files, and so does gaitswarm-view --log.
//
// Pure: text in, text out; the callers own the files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proto/monitor_messages.hpp"

namespace gs::proto {

/// rcssserver3d's `$monitorLoggerStep` (spark.rb): seconds of simulation time between two lines.
inline constexpr double kMonitorLogStep = 0.2;
/// A full state at least this often, s of simulation time (MonitorLogger::EndCycle).
inline constexpr double kMonitorLogFullEvery = 3.0;

/// The cycles (0.02 s each) between two log lines of `step_s` seconds (a --monitor-log-step).
/// Throws std::invalid_argument naming the flag when it is not a multiple of the cycle in
/// 0.02..2000 s.
[[nodiscard]] int monitor_log_cycles(double step_s);

/// One line of a log: its number in the file (1-based) and its text without the line break
/// (a trailing '\r' removed).
struct LogLine {
  std::size_t number = 0;
  std::string_view text;
};

/// The non-empty lines of a log's text, in order (empty lines are skipped, as SimSpark's log
/// player skips them). The views point into `text`.
[[nodiscard]] std::vector<LogLine> split_log_lines(std::string_view text);

/// When the next log line must be a full state, by MonitorLogger's rule.
class LogSchedule {
 public:
  /// Whether the line written at simulation time `now` (s) must be a full state, given the
  /// scene's shape version (bumped by the caller whenever robots join or leave). Records the
  /// answer: call once per line written.
  [[nodiscard]] bool full_line(double now, std::uint64_t shape_version);

 private:
  bool any_ = false;
  double last_full_ = 0.0;
  std::uint64_t shape_ = 0;
};

/// Turns a monitor stream (messages as a monitor receives them, any rate, full states and
/// updates of every transform or of the changed ones only) into log lines written at the
/// caller's times: a full state (the last full header with the newest time, play mode, scores
/// and teams; the graph with every transform up to date) or an update of every transform.
/// What an agent uses to record the stream of the server it walks on.
class StreamLog {
 public:
  /// Takes one message. Returns an Error when it does not parse or is an update that does not
  /// fit the graph (the line is then skipped; the next full state mends it).
  [[nodiscard]] std::optional<Error> feed(std::string_view text);

  /// Whether a full state has been fed (before it, there is nothing to write).
  [[nodiscard]] bool ready() const { return graph_.has_value(); }

  /// The line to write at simulation time `now` (s): a full state or an update, by LogSchedule.
  /// Empty before ready().
  [[nodiscard]] std::string line(double now);

 private:
  EnvironmentHeader header_;          // the last full header, time etc. kept current
  std::optional<SceneGraph> graph_;   // the last full graph with every update applied
  std::uint64_t shape_ = 0;           // bumped at every full state fed
  LogSchedule schedule_;
};

}  // namespace gs::proto
