// gaitswarm-view's wiring: the monitor link (or, with --log, the log player) feeds a SceneTracker, a timer sends the scene to the
// browsers at the frame rate, another polls the run folder, and the web server serves the page.
// One io_context thread runs it all; the simulator is only ever read from, so the view cannot
// hold it back (a view that falls behind is the one that loses frames, see MonitorLink).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <spdlog/spdlog.h>
#include <string>

#include "view/log_player.hpp"
#include "view/monitor_link.hpp"
#include "view/own_sim.hpp"
#include "view/run_compare.hpp"
#include "view/run_watch.hpp"
#include "view/scene.hpp"
#include "view/web_server.hpp"

namespace gs::view {

/// Everything gaitswarm-view is told on its command line.
struct AppOptions {
  MonitorLinkOptions monitor;
  WebOptions web;
  std::filesystem::path run_dir;    ///< empty: no run panel
  double fps = 30.0;                ///< scene frames per second to the browsers, 1..120
  std::chrono::milliseconds run_poll{500};
  std::filesystem::path three_dir;  ///< libjs-three's folder
  std::filesystem::path web_dir;    ///< empty: the page compiled in
  std::string port_file;            ///< when set, the HTTP port is written there once listening
  bool monitor_enabled = true;      ///< false: no simulator to watch (runs compared only)
  std::optional<OwnSimOptions> own;  ///< --gait / --run alone: a simulator and an agent of the view's own
  std::vector<std::filesystem::path> compare;  ///< --run more than once: the runs side by side
  std::filesystem::path log_file;   ///< --log: play this monitor log instead of a simulator's stream
  std::optional<double> log_step;   ///< --log-step, s (default: inferred, see view/log_player.hpp)

  /// Throws std::invalid_argument naming the option when a value is out of range.
  void validate() const;
};

class App {
 public:
  /// Loads the assets and binds the HTTP port; throws std::runtime_error when either fails.
  App(asio::io_context& io, AppOptions options, std::shared_ptr<spdlog::logger> log);

  /// Starts the monitor link, the web server and the timers.
  void start();
  /// Stops them all; io_context::run returns once their handlers are done.
  void stop();

  [[nodiscard]] unsigned short http_port() const { return web_.port(); }

 private:
  void on_frames(const std::vector<std::string_view>& frames);
  void on_link(LinkState state, const std::string& detail);
  void tick();
  void poll_run();
  void poll_own();
  std::vector<Frame> welcome();
  // --log: the player instead of the monitor link (see view/log_player.hpp)
  void tick_log();
  void on_log_control(const std::string& message);

  asio::io_context& io_;
  AppOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  WebServer web_;
  std::shared_ptr<MonitorLink> link_;
  SceneTracker tracker_;
  std::optional<RunWatcher> run_;
  std::unique_ptr<OwnSim> own_;
  std::optional<RunCompare> compare_;
  Frame last_own_, last_compare_;
  asio::steady_timer frame_timer_;
  asio::steady_timer run_timer_;
  asio::steady_timer own_timer_;
  Frame last_scene_, last_status_;
  std::uint64_t seq_ = 0;
  std::uint64_t sent_messages_ = ~std::uint64_t{0};
  std::size_t rows_sent_ = 0;
  std::optional<std::string> refused_logged_;  // the run's refusal last logged (RunState::refused)
  bool asked_full_ = false;
  std::uint64_t bad_frames_ = 0;
  std::uint64_t skipped_frames_ = 0;  // stale updates not parsed (see on_frames)
  std::string last_failure_;
  bool stopped_ = false;
  bool link_started_ = false;  // the own simulator's monitor is read once it listens
  std::optional<LogPlayback> playback_;
  std::chrono::steady_clock::time_point last_tick_{};
  std::uint64_t sent_version_ = ~std::uint64_t{0};
  bool log_started_ = false;  // playback starts when the first browser comes
};

}  // namespace gs::view
