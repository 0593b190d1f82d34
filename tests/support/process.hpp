// Helpers of the process tests: spawn the real executables with their output in a log file, read
// the port a process bound, wait for or kill a process, read files, a fresh folder per case
// (standard library only; tests/common/cluster_process.hpp adds a whole cluster).
#pragma once

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/types.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace gs::test {

/// One child process whose stdout and stderr go to `log`.
struct Process {
  pid_t pid = -1;
  std::string log;
};

/// Starts `args[0]` with `args` (stdout and stderr appended to `log`). Throws on failure.
inline Process spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return Process{pid, log};
}

/// Waits up to `seconds` for `p` to exit and returns its exit code; kills it and returns -1 on
/// timeout (-2 when it died of a signal, -3 when it was not running).
inline int wait_exit(Process& p, double seconds) {
  if (p.pid <= 0) return -3;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(p.pid, &status, WNOHANG);
    if (r == p.pid) {
      p.pid = -1;
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      return -2;
    }
    if (std::chrono::steady_clock::now() > end) {
      ::kill(p.pid, SIGKILL);
      ::waitpid(p.pid, &status, 0);
      p.pid = -1;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

/// Kills `p` with `sig` and reaps it.
inline void kill_process(Process& p, int sig = SIGKILL) {
  if (p.pid <= 0) return;
  ::kill(p.pid, sig);
  int status = 0;
  ::waitpid(p.pid, &status, 0);
  p.pid = -1;
}

/// The whole text of a file ("" when it does not exist).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Waits up to `seconds` for `path` to hold a port number and returns it. Throws on timeout.
inline std::string wait_port(const std::string& path, double seconds = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    std::string t = read_text(path);
    while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
    if (!t.empty()) return t;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  throw std::runtime_error("no port in " + path);
}

/// Waits up to `seconds` until `path` has at least `n` lines.
inline bool wait_lines(const std::string& path, std::size_t n, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    const std::string t = read_text(path);
    std::size_t lines = 0;
    for (char c : t) lines += c == '\n' ? 1 : 0;
    if (lines >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

/// A fresh, empty folder under the temporary directory.
inline std::string fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("gs-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// A process stopped (SIGTERM, then waited for up to 5 s) when it goes out of scope.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& log) : p_(spawn(args, log)) {}
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  void stop() {
    if (p_.pid <= 0) return;
    ::kill(p_.pid, SIGTERM);
    wait_exit(p_, 5.0);
  }

 private:
  Process p_;
};

}  // namespace gs::test

