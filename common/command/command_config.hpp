// The command objective's configuration: an external program evaluates one position per run.
// The particle client writes the position's parameters to a params file, fills the command
// template, runs it with a working directory, environment and time limit, and reads the fitness
// back (docs/command-objective.md). It is the run config's "objective_config" when "objective"
// is "command":
//
//   {"command": "PROGRAM ARGS..." (run by /bin/sh -c) | ["PROGRAM", "ARG", ...] (run as is),
//    "workdir": "DIR",                 the command's working directory (default: the evaluation's
//                                      own folder, where {params} and {out} are)
//    "env": {"NAME": "VALUE", ...},    set in its environment
//    "time_limit_s": 300,              then its process group is killed and the evaluation failed
//    "params": {"format": "tsv" | "json", "base": "FILE", "file": "params.txt"},
//    "fitness": {"from": "out"} | {"from": "stdout", "key": "F"},
//    "sense": "maximised" | "minimised",
//    "server": {"per": "evaluation" | "client", "program": "gaitswarm-sim", "args": [...],
//               "command": "TEMPLATE" | [...], "workdir": "DIR", "start_timeout_s": 30},
//    "keep_files": false}
//
// Templates (command, workdir, env values, server command) take the placeholders {params} (the
// params file), {out} (where the command may write its fitness), {host}, {port}, {mport} (the
// server's address: its own server, or the client's --sim and --monitor-port), {seed} (a number
// fixed by the run seed and the position) and {workdir} (the command's working directory);
// {{ and }} are literal braces. They also expand $NAME and ${NAME} from the client's
// environment (${NAME:-DEFAULT} when it may be unset; $$ is a literal $); an unset variable is an
// error that names it and the key.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gs::command {

/// A command line template: a shell string, or an argument list.
struct CommandTemplate {
  bool shell = true;               ///< true: one string for /bin/sh -c; false: argv
  std::vector<std::string> parts;  ///< the string (shell) or the arguments
};

/// How the evaluation gets its server when the config asks for one of its own.
struct ServerConfig {
  enum class Per { evaluation, client };
  Per per = Per::evaluation;
  /// A gaitswarm-sim when `command` is empty: this program (empty: the one beside the client's
  /// executable, else gaitswarm-sim in PATH) with --sync, ports 0 and a port file, then `args`.
  std::string program;
  std::vector<std::string> args;
  /// Any other server (a real rcssserver3d): a template with {port} and {mport}, which the
  /// client fills with free ports; it is ready when both listen.
  std::optional<CommandTemplate> command;
  std::string workdir;            ///< the server command's working directory (template)
  double start_timeout_s = 30.0;  ///< until it listens, s
};

/// A validated command objective.
struct CommandConfig {
  std::vector<std::string> names;  ///< the parameter name of each position coordinate
  CommandTemplate command;
  std::string workdir;  ///< template; empty: the evaluation's folder
  std::map<std::string, std::string> env;
  double time_limit_s = 300.0;
  enum class Format { tsv, json };
  Format format = Format::tsv;
  std::string base;  ///< a params file of fixed keys merged under the particle's (empty: none)
  std::string params_file = "params.txt";
  enum class From { out, stdout_json };
  From from = From::out;
  std::string key;  ///< the JSON key (from stdout); dots go into objects ("trial.F")
  bool maximised = true;
  std::optional<ServerConfig> server;
  bool keep_files = false;
};

/// Looks up an environment variable (empty optional: unset).
using EnvLookup = std::function<std::optional<std::string>(const std::string&)>;

/// The process environment.
[[nodiscard]] EnvLookup process_env();

/// Builds and checks the config for a run whose coordinates are named `names` (every one
/// non-empty and distinct). Every template is checked for unknown placeholders and its $NAME
/// references against `env` (the base file too, which must be readable). Throws
/// std::invalid_argument naming the key ("objective_config.command: ...") for a missing
/// command, an unknown key or placeholder, an unset variable, a value of the wrong type or range.
[[nodiscard]] CommandConfig parse_command_config(const std::vector<std::string>& names, const nlohmann::json& config,
                                                 const EnvLookup& env = process_env());

/// The placeholders' values of one evaluation.
using Values = std::map<std::string, std::string>;

/// The placeholder names a template may use.
[[nodiscard]] const std::vector<std::string>& placeholder_names();

/// Fills `text`: placeholders from `values` (quoted for /bin/sh when `shell` and a value holds
/// anything but [A-Za-z0-9_./:=+,@%-]), $NAME from `env`. Throws std::invalid_argument naming
/// `key` for an unknown placeholder, one without a value, an unset variable or an unclosed brace.
[[nodiscard]] std::string fill(const std::string& text, const Values& values, const EnvLookup& env, bool shell,
                               const std::string& key);

/// The argv of a filled command template (["/bin/sh", "-c", TEXT] for a shell string).
[[nodiscard]] std::vector<std::string> fill_command(const CommandTemplate& t, const Values& values,
                                                    const EnvLookup& env, const std::string& key);

/// One entry of a params file, in file order.
using ParamEntries = std::vector<std::pair<std::string, nlohmann::json>>;

/// Reads a params file: tsv (name, a tab or spaces, value per line; '#' and '//' start a
/// comment; a value that parses as a number becomes one) or json (an object). Throws
/// std::invalid_argument naming `path` when it cannot be read or parsed.
[[nodiscard]] ParamEntries read_params(const std::string& path, CommandConfig::Format format);

/// The text of a params file: `base` with `names[i]` = `values[i]` set over it (a name not in
/// the base is added at the end), numbers with 17 significant digits.
[[nodiscard]] std::string format_params(const ParamEntries& base, const std::vector<std::string>& names,
                                        const std::vector<double>& values, CommandConfig::Format format);

/// Reads the fitness: from `out_text` (the first token of the {out} file) or the last line of
/// `stdout_text` that is a JSON object (its `key`). Returns the number, or the failure: kind
/// ("no_fitness", "garbage", "not_finite") and what was found.
struct FitnessRead {
  std::optional<double> value;
  std::string kind;
  std::string reason;
};
[[nodiscard]] FitnessRead read_fitness(const CommandConfig& c, const std::optional<std::string>& out_text,
                                       const std::string& stdout_text);

}  // namespace gs::command
