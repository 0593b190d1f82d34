// What the gaitswarm-agent subcommands share: the gait argument and the flags of a session
// with a server (--host --port --monitor-port --team --unum --type) and of a walk trial.
#pragma once
#include <optional>
#include <vector>

#include <boost/program_options.hpp>
#include <spdlog/spdlog.h>
#include <string>

#include "agent/runtime/monitor_recorder.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trial.hpp"
#include "agent/walk/gait_params.hpp"

namespace gs::agent {

/// A preset name (default, table2, constant-height) or a JSON file of parameters whose keys
/// override the defaults. Throws std::invalid_argument naming the argument and what is wrong.
[[nodiscard]] walk::GaitParams load_gait(const std::string& what);

/// Adds the session flags: --host --port --monitor-port --team --unum --type --timeout-ms.
void add_session_options(boost::program_options::options_description& opts);

/// `args` with each negative number that follows a composing multitoken option (--target 7.5 -3)
/// written as another occurrence of that option (--target 7.5 --target=-3): the option parser
/// would take "-3" for a short option. parse_subcommand applies it.
[[nodiscard]] std::vector<std::string> spell_negative_values(const boost::program_options::options_description& opts,
                                                             const std::vector<std::string>& args);

/// Parses subcommand `name`'s flags into `vm` (--help printed, the log level set); returns the
/// exit code to stop with (0 after --help, 1 on a bad flag, said on stderr), or -1 to go on.
int parse_subcommand(const char* name, const boost::program_options::options_description& opts,
                     const std::vector<std::string>& args, boost::program_options::variables_map& vm);

/// The session options the flags give. Throws std::invalid_argument naming the flag.
[[nodiscard]] runtime::SessionOptions session_options(const boost::program_options::variables_map& vm);

/// The monitor port, or 0 when --no-trainer was given.
[[nodiscard]] unsigned short monitor_port(const boost::program_options::variables_map& vm);

/// Adds --monitor-log FILE and --monitor-log-step S (trial, goto).
void add_monitor_log_options(boost::program_options::options_description& opts);

/// What to record when --monitor-log was given (a monitor connection of its own to --host and
/// --monitor-port), else nothing. Throws std::invalid_argument naming the flag.
[[nodiscard]] std::optional<runtime::RecorderOptions> recorder_options(const boost::program_options::variables_map& vm);

/// Says what the recorder wrote (info) and what it skipped (a warning).
void log_recording(spdlog::logger& log, const runtime::MonitorRecorder& recorder, const std::string& path);

/// Adds the walk-trial flags: --duration --settle --x --y --heading --forward --lateral --turn
/// --gamma1 --gamma2 --gamma3 --shake-threshold --shake-penalty --fall-penalty --kp --no-trainer.
void add_trial_options(boost::program_options::options_description& opts);

/// The trial options the flags give (validated). Throws std::invalid_argument naming the flag.
[[nodiscard]] runtime::TrialOptions trial_options(const boost::program_options::variables_map& vm);

/// Says, once per session each, what the agent did about a server that sent unusable values or
/// whose clock stepped off the 20 ms grid (call it after each trial or evaluation).
class SessionNotes {
 public:
  void log(spdlog::logger& log, const runtime::ServerNotes& notes);

 private:
  bool said_skipped_ = false, said_clock_ = false;
};

}  // namespace gs::agent
