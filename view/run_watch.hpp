// A run folder as the view shows it, read again whenever it grows: the rounds of history.jsonl
// (gBest and each swarm's lBest against evaluations), best.json (the best gait's parameters) and
// the particle clients' logs in logs/client-*.log (which robot each particle drives, its latest
// fitness and speed; the best gait's speed is the speed of the trial that scored it).
//
// Values are shown as the run speaks of them: a walk run in the walk fitness F (maximised), any
// other run in its quantity and sense. Files of older versions are converted as they are read
// (common/formats.hpp: version 1 history held a walk's -F); a newer version or another file is
// not shown, and RunState::refused says why.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gs::view {

/// One line of history.jsonl.
struct RunRound {
  int round = 0;
  std::int64_t evaluations = 0;
  std::optional<double> gbest;               ///< F for a walk run, else the minimised fitness
  std::vector<std::optional<double>> lbest;  ///< one per swarm, same sign as gbest; empty when not reporting
  double seconds = 0.0;                      ///< since the run started, s
};

/// What one particle client's log says of it.
struct ParticleStatus {
  std::string log;           ///< the log file's name, e.g. "client-0-3.log"
  int swarm = -1;            ///< -1 until the log says "client S/C joined"
  int client = -1;
  std::string side;          ///< "left"/"right": the robot it drives, from its trial lines
  int unum = 0;              ///< 0 until the first trial line
  int trials = 0;            ///< trials it logged
  std::optional<double> F;   ///< its latest trial's walk fitness
  std::optional<double> speed;  ///< its latest trial's speed, m/s
  bool fell = false;         ///< whether the latest trial fell
};

/// best.json.
struct BestGait {
  std::vector<std::string> names;
  std::vector<double> position;
  std::optional<double> fitness;  ///< F for a walk run
  int round = 0;
  std::int64_t evaluations = 0;
  std::optional<double> speed;    ///< m/s, when a client's log has the trial that scored it
  std::string gait_json;          ///< the "gait" object as JSON text, or ""
};

/// Everything read from the folder so far.
struct RunState {
  bool walk = false;                ///< a walk run (fitness F, maximised)
  int swarms = 0;                   ///< the widest lbest list seen
  std::vector<RunRound> rounds;
  std::optional<BestGait> best;
  std::vector<ParticleStatus> particles;  ///< by log file name
  std::optional<std::string> stop;  ///< the stop reason once the master stopped
  std::int64_t bad_lines = 0;       ///< history lines that did not parse or were refused (skipped)
  /// why the last refused record was not shown (a newer format version, another kind of file):
  /// names the file, its version and the versions read
  std::optional<std::string> refused;
};

/// Follows one run folder. Files that do not exist yet are simply not there yet.
class RunWatcher {
 public:
  /// Watches `dir` (history.jsonl, best.json, logs/client-*.log).
  explicit RunWatcher(std::filesystem::path dir);

  /// Reads what was added since the last poll (whole lines only). Returns true when the state
  /// changed. When history.jsonl shrank (a new run, or a master that resumed and rewrote it) the
  /// rounds are read again from the start and restarted() says so until the next poll.
  bool poll();

  [[nodiscard]] const RunState& state() const { return state_; }
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  /// Whether the last poll started the rounds over.
  [[nodiscard]] bool restarted() const { return restarted_; }

  /// The particle driving robot (`side`, `unum`), or null.
  [[nodiscard]] const ParticleStatus* particle_of(const std::string& side, int unum) const;

 private:
  // a file read line by line from where the last read stopped
  struct Tail {
    std::uintmax_t offset = 0;
    std::string partial;
  };
  bool read_history();
  bool read_best();
  bool read_logs();
  bool read_log(const std::filesystem::path& file, ParticleStatus& p, Tail& tail);
  void match_best_speed();

  std::filesystem::path dir_;
  RunState state_;
  Tail history_;
  std::filesystem::file_time_type best_time_{};
  std::uintmax_t best_size_ = 0;
  std::map<std::string, Tail> log_tails_;
  std::vector<std::pair<double, double>> trials_;  // (F, speed) of every trial logged, for the best's speed
  bool restarted_ = false;
};

}  // namespace gs::view
