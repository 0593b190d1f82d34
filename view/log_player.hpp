// gaitswarm-view --log: plays a monitor log (rcssserver3d's sparkmonitor.log, or one written by
// gaitswarm-sim --monitor-log or gaitswarm-agent --monitor-log; proto/monitor_log.hpp) into a
// SceneTracker, as the live stream would have been: play, pause, speed and seek.
//
// The log's time: line k (of the lines that parse) is at k x step from the first. The step is
// --log-step when given, else the game clock's advance between lines when it runs (the most
// common one), else rcssserver3d's $monitorLoggerStep, 0.2 s (RoboViz reads logs the same way).
// A seek starts from the last full state at or before the target and applies the updates up to
// it, so that logs whose updates carry only what changed (rcssserver3d's) play right from any
// point. A line that does not parse is reported with its line number and left out; the others
// play.
//
// Pure apart from reading the file: no sockets, no clock (the caller says how far to move).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "view/scene.hpp"

namespace gs::view {

/// A line of the log that was left out, and why.
struct LogProblem {
  std::size_t line = 0;  ///< 1-based line number in the file
  std::string reason;
};

/// One playable line of the log.
struct LogFrame {
  std::size_t line = 0;            ///< 1-based line number in the file
  std::size_t offset = 0, size = 0; ///< where its text is in the player's copy of the file
  bool full = false;               ///< a full state (RSG)
  std::optional<double> game_time; ///< the header's (time T), s
};

/// Where the step of the log came from.
enum class StepSource { flag, game_time, default_step };

class LogPlayer {
 public:
  /// Indexes `text` (the whole log). `step` (s, > 0) overrides the inferred one. Throws
  /// std::invalid_argument when no line of the log parses (it is then no monitor log) or the
  /// step is not positive.
  explicit LogPlayer(std::string text, std::optional<double> step = std::nullopt);

  /// Reads `path`; throws std::runtime_error naming it when it cannot be read, else as above.
  [[nodiscard]] static LogPlayer load(const std::filesystem::path& path, std::optional<double> step = std::nullopt);

  [[nodiscard]] std::size_t frames() const { return frames_.size(); }
  [[nodiscard]] const LogFrame& frame_info(std::size_t k) const { return frames_.at(k); }
  /// The text of frame k (valid while the player lives and is not moved).
  [[nodiscard]] std::string_view text(std::size_t k) const {
    return std::string_view(text_).substr(frames_.at(k).offset, frames_.at(k).size);
  }
  [[nodiscard]] const std::vector<LogProblem>& problems() const { return problems_; }
  /// Seconds between two frames.
  [[nodiscard]] double step() const { return step_; }
  [[nodiscard]] StepSource step_source() const { return step_source_; }
  /// The time of the last frame, s.
  [[nodiscard]] double duration() const { return static_cast<double>(frames_.size() - 1) * step_; }

  /// Moves to the frame at time `t` (s from the first frame, clamped to the log): the last
  /// frame whose time is at or before t.
  void seek(double t);
  /// Moves to frame k (clamped).
  void seek_frame(std::size_t k);

  /// The current frame's index and time, s.
  [[nodiscard]] std::size_t frame() const { return current_; }
  [[nodiscard]] double time() const { return static_cast<double>(current_) * step_; }

  /// The scene as of the current frame.
  [[nodiscard]] SceneTracker& tracker() { return tracker_; }
  /// Bumped whenever the current frame changes (the scene must be sent again).
  [[nodiscard]] std::uint64_t version() const { return version_; }

  /// Updates applied during seeks that did not fit the graph (reported once each in problems()).
  [[nodiscard]] std::uint64_t misfits() const { return misfits_; }

 private:
  void feed(std::size_t k);

  std::string text_;
  std::vector<LogFrame> frames_;
  std::vector<LogProblem> problems_;
  double step_ = 0.2;
  StepSource step_source_ = StepSource::default_step;
  SceneTracker tracker_;
  std::size_t current_ = 0;
  bool fed_ = false;  // whether the tracker holds frame current_
  std::uint64_t version_ = 0;
  std::uint64_t misfits_ = 0;
  std::vector<bool> misfit_reported_;
};

/// The playback's state as the page controls it: the player, playing or paused, the speed.
class LogPlayback {
 public:
  /// Speeds the page offers, lowest and highest.
  static constexpr double kMinSpeed = 0.25, kMaxSpeed = 8.0;

  /// Paused at the first frame; the caller starts it (the view does when the first browser comes).
  explicit LogPlayback(LogPlayer player, std::string file) : player_(std::move(player)), file_(std::move(file)) {}

  /// Applies a control from the page: {"play":bool}, {"speed":x}, {"seek":t}, {"frame":k} or
  /// {"step":±1} (one frame on). Returns an empty string when it applied, else why not.
  std::string control(std::string_view json);

  /// Moves playback on by `wall_seconds` of wall time (times the speed) when playing; stops at
  /// the end. Returns whether the frame changed.
  bool advance(double wall_seconds);

  [[nodiscard]] LogPlayer& player() { return player_; }
  [[nodiscard]] bool playing() const { return playing_; }
  [[nodiscard]] double speed() const { return speed_; }

  /// The "log" frame for the page: {"type":"log","file":..,"frames":N,"step":S,"step_source":..,
  /// "duration":D,"time":T,"frame":K,"line":L,"game_time":G|null,"playing":B,"speed":X,
  /// "problems":[{"line":L,"reason":..},..] (the first 20),"problem_count":N}.
  [[nodiscard]] std::string frame_json() const;

 private:
  LogPlayer player_;
  std::string file_;
  bool playing_ = false;
  double speed_ = 1.0;
  double position_ = 0.0;  // s, may lie between frames
};

}  // namespace gs::view
