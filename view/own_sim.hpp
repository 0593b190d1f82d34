// gaitswarm-view --gait FILE (or --run DIR alone): the view starts a simulator and an agent of its
// own and watches a gait walk, trial after trial, without anything set up by hand.
//
// The simulator is gaitswarm-sim in sync mode with ground truth (--sync --sense-mypos, as the
// trials of a run use it) on two free loopback ports; the agent is `gaitswarm-agent trial` with
// the gait (for a run: its best.json, read again for every trial, so a better gait walks as soon
// as the master writes it), one trial per agent process, paced to real time and publishing its
// footstep plan and clocks (agent/cli_publish.hpp). Its JSON result line gives the trial's
// figures (F, speed, fell).
//
// Children: each runs in a process group of its own and dies with the view (PR_SET_PDEATHSIG),
// also when the view crashes; stop() ends them (SIGTERM, then SIGKILL). A child that dies is
// reported and started again; after `max_failures` failures in a row the view stops trying and
// says why.
#pragma once

#include <chrono>
#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace gs::view {

/// How the view's own simulator and agent run.
struct OwnSimOptions {
  std::filesystem::path gait;      ///< a gait JSON or a best.json; empty with run_dir
  std::filesystem::path run_dir;   ///< --run DIR: walk DIR/best.json; empty with gait
  std::filesystem::path sim_exe;   ///< gaitswarm-sim
  std::filesystem::path agent_exe; ///< gaitswarm-agent
  std::filesystem::path work_dir;  ///< the children's logs, port file and side channel
  unsigned short agent_port = 0;   ///< the simulator's ports (choose_ports fills them)
  unsigned short monitor_port = 0;
  double pace = 1.0;               ///< the walk at this many times real time, 0.1..100
  double duration = 10.0;          ///< walking time of a trial, s
  int max_failures = 5;            ///< failures in a row before giving up

  /// Throws std::invalid_argument naming the option when a value is out of range or a program
  /// or the gait file is missing.
  void validate() const;
};

/// The programs next to the view's own binary in a build tree (build/view/gaitswarm-view ->
/// build/sim_server/gaitswarm-sim, build/agent/gaitswarm-agent), or beside it in an install's
/// bin/; empty when neither exists. `self` is the view's path (/proc/self/exe).
[[nodiscard]] std::filesystem::path sibling_program(const std::filesystem::path& self, const std::string& folder,
                                                    const std::string& name);

/// Two free TCP ports on 127.0.0.1 (asked of the system, then let go for the simulator to bind).
void choose_ports(OwnSimOptions& o);

/// One finished trial as the agent's JSON result line says.
struct OwnTrial {
  int trial = 0;
  double F = 0.0;
  double speed = 0.0;  ///< m/s
  double walked = 0.0; ///< s
  bool fell = false;
};

/// A planned footstep on the field.
struct PlannedStep {
  bool left = true;
  double x = 0.0, y = 0.0, yaw = 0.0;  ///< m, rad
  double land = 0.0;                   ///< sim time of the landing, s
};

/// What the page shows of the own simulator and agent.
struct OwnState {
  std::string gait;           ///< the gait file walked
  std::string phase = "starting";  ///< starting, walking, restarting, waiting, stopped
  std::string detail;         ///< the latest event (a child that died, a reloaded gait, why it stopped)
  int trial = 0;              ///< the trial under way (numbered from 1)
  std::deque<OwnTrial> trials;  ///< the last 20 finished
  int falls = 0;              ///< of every finished trial
  int finished = 0;
  std::optional<double> sim_time;  ///< the server's clock, s, from the agent's ticks
  int plan_trial = 0;
  std::vector<PlannedStep> plan;
};

/// Reads the agent's last JSON result line of `output` (stdout of `trial --json`): nullopt when
/// there is none or it lacks F or speed.
[[nodiscard]] std::optional<OwnTrial> parse_trial_result(const std::string& output, int trial);

/// Folds one line of the agent's side channel (agent/cli_publish.hpp) into `s`; returns whether
/// it was a line of that channel.
bool apply_publish_line(OwnState& s, const std::string& line);

/// The own frame of `s` (view/frames.hpp).
[[nodiscard]] std::string own_frame(const OwnState& s);

/// Runs and watches the two children; poll() from a timer of the view's event loop.
class OwnSim {
 public:
  explicit OwnSim(OwnSimOptions options);
  ~OwnSim();
  OwnSim(const OwnSim&) = delete;
  OwnSim& operator=(const OwnSim&) = delete;

  /// Starts, reaps and restarts the children as needed and reads the side channel. Returns true
  /// when the state changed. Never blocks for long.
  bool poll();
  /// Ends both children (agent first). Idempotent.
  void stop();

  [[nodiscard]] const OwnState& state() const { return state_; }
  /// Whether the simulator has opened its ports (its monitor can be read).
  [[nodiscard]] bool sim_up() const { return sim_up_; }
  [[nodiscard]] const OwnSimOptions& options() const { return options_; }

 private:
  struct Child {
    pid_t pid = -1;
    std::string log;
  };
  void start_sim();
  void start_agent();
  void on_agent_exit(int status);
  void on_sim_exit(int status);
  void fail(const std::string& what);
  bool read_channel();
  [[nodiscard]] std::filesystem::path gait_file() const;

  OwnSimOptions options_;
  OwnState state_;
  Child sim_, agent_;
  int failures_ = 0;
  bool sim_up_ = false;
  std::chrono::steady_clock::time_point sim_started_{}, next_start_{};
  std::uintmax_t channel_offset_ = 0;
  std::string channel_partial_;
  std::filesystem::file_time_type gait_time_{};
  bool stopped_ = false;
};

}  // namespace gs::view
