// The command objective (command_config.hpp): one external run per evaluation. Each evaluation
// gets a folder of its own (the params file, {out}, the command's stdout and stderr), and, when
// the config asks, a server of its own (a fresh gaitswarm-sim on ports the system picks, or any
// server command on free ports), started and stopped by the objective. What goes wrong in an
// evaluation is a result, not a crash: it throws cluster::EvaluationFailed with a kind ("exit",
// "timeout", "no_fitness", "garbage", "not_finite", "server") and the reason, and leaves nothing
// running (the command's and the server's process groups are killed; see process.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/command/command_config.hpp"
#include "common/command/process.hpp"

namespace gs::command {

/// What the objective needs besides its config.
struct CommandContext {
  std::string host = "127.0.0.1";  ///< the server's address when the config starts none (--sim)
  unsigned short port = 3100;      ///< its agent port
  unsigned short mport = 3200;     ///< its monitor port
  std::uint64_t run_seed = 1;      ///< the run's seed ({seed} mixes it with the position)
  std::string sim_program;         ///< gaitswarm-sim to start when the config names none
  std::string scratch;             ///< where evaluation folders go (empty: $TMPDIR or /tmp)
};

/// One evaluation's outcome and what it cost.
struct CommandRun {
  double fitness = 0.0;  ///< in the config's sense (as the command reported it)
  double seconds = 0.0;  ///< the command's wall time, s
  std::string folder;    ///< its folder (removed unless keep_files)
};

/// An objective bound to a config; not thread safe (one evaluation at a time).
class CommandObjective {
 public:
  CommandObjective(CommandConfig config, CommandContext context);
  ~CommandObjective();
  CommandObjective(const CommandObjective&) = delete;
  CommandObjective& operator=(const CommandObjective&) = delete;

  /// Runs one evaluation of `position` (one value per config name) and returns its fitness in
  /// the config's sense. Throws cluster::EvaluationFailed for a failed evaluation, and
  /// std::invalid_argument for a position of the wrong size.
  CommandRun run(std::span<const double> position);

  /// The minimised value the swarm core takes (the fitness, or its negative when maximised).
  double operator()(std::span<const double> position);

  /// The {seed} of `position`.
  [[nodiscard]] std::uint64_t seed_of(std::span<const double> position) const;

 private:
  struct Server;
  void start_server(const std::string& folder);
  void stop_server();

  CommandConfig config_;
  CommandContext context_;
  ParamEntries base_;
  std::unique_ptr<Server> server_;
  std::int64_t evaluations_ = 0;
};

/// gaitswarm-sim beside `exe` (its folder, or ../sim_server/ in a build tree), else "gaitswarm-sim".
[[nodiscard]] std::string sibling_sim_program(const std::string& exe);

}  // namespace gs::command
