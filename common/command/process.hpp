// Child processes for the command objective: a program started in a process group of its own,
// with a working directory, extra environment and its output sent to files, that is stopped as
// a group, and that never outlives the process that started it.
//
// NOTE: the group's leader is a small supervisor (forked from us, no exec) that starts the
// program in the same group and waits for it. It asks the kernel for a signal when its parent
// dies (PR_SET_PDEATHSIG) and then kills the whole group, so that even a client killed with
// SIGKILL leaves nothing running: an agent that keeps running after writing its fitness, or a
// server. A program that leaves the group (setsid) escapes this. The supervisor exits with the
// program's status (128 + N for a signal N). PR_SET_PDEATHSIG fires when the *thread* that
// forked exits: start children from a thread that lives as long as they should.
#pragma once

#include <sys/types.h>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gs::command {

/// What to start.
struct Spawn {
  std::vector<std::string> argv;           ///< the program and its arguments (argv[0] looked up in PATH)
  std::string workdir;                     ///< its working directory (empty: ours)
  std::map<std::string, std::string> env;  ///< set in its environment, over ours
  std::string stdout_path = "/dev/null";   ///< where its standard output goes
  std::string stderr_path = "/dev/null";   ///< and its standard error
};

/// A started process group; stopping it is the owner's job (the destructor kills what is left).
class Process {
 public:
  /// Starts `spawn`. Throws std::runtime_error when fork fails; a program that cannot be
  /// executed (missing, no permission, bad working directory) exits with status 127.
  explicit Process(const Spawn& spawn);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  /// The group's id (the supervisor's pid).
  [[nodiscard]] pid_t group() const { return pid_; }

  /// The exit status once the program has ended (0..255; 128 + N for signal N), else nothing;
  /// does not block.
  [[nodiscard]] std::optional<int> poll();

  /// Waits up to `limit` for the end; the status, or nothing on timeout.
  std::optional<int> wait_for(std::chrono::duration<double> limit);

  /// Stops the whole group: `first` (e.g. SIGINT or SIGTERM) to every member, up to `grace` for
  /// the supervisor to end, then SIGKILL to the group. Returns the status if it ended.
  std::optional<int> stop(int first, std::chrono::duration<double> grace);

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

/// A TCP port of 127.0.0.1 that was free a moment ago (bound to port 0 and released).
[[nodiscard]] unsigned short free_port();

/// Whether something listens on TCP `port` (from /proc/net/tcp and tcp6: no connection is made,
/// which on a simulator's agent port would create a robot).
[[nodiscard]] bool listening(unsigned short port);

}  // namespace gs::command
