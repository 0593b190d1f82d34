#include "common/command/process.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace gs::command {
namespace {

// the program's path: as given when it names a folder, else the first executable in PATH
std::string resolve(const std::string& program) {
  if (program.find('/') != std::string::npos) return program;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return program;  // execve fails and the program exits 127
}

// our environment with `extra` set over it, as NAME=VALUE strings
std::vector<std::string> environment(const std::map<std::string, std::string>& extra) {
  std::vector<std::string> out;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    if (!extra.count(name)) out.push_back(entry);
  }
  for (const auto& [name, value] : extra) out.push_back(name + "=" + value);
  return out;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// the supervisor's handlers: a stop signal is for the program (it gets it through the group);
// the parent's death kills the whole group
void ignore_signal(int) {}
void parent_died(int) {
  ::kill(0, SIGKILL);
}

int status_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

// NOTE: runs between fork and exit in the child: async-signal-safe calls only
[[noreturn]] void supervise(pid_t parent, const char* path, char* const* argv, char* const* envp, const char* workdir,
                            const char* out_path, const char* err_path) {
  ::setpgid(0, 0);
  ::syscall(SYS_close_range, 3U, ~0U, 0U);
  struct sigaction quiet {};
  quiet.sa_handler = ignore_signal;
  ::sigaction(SIGINT, &quiet, nullptr);
  ::sigaction(SIGTERM, &quiet, nullptr);
  struct sigaction death {};
  death.sa_handler = parent_died;
  ::sigaction(SIGUSR2, &death, nullptr);
  ::prctl(PR_SET_PDEATHSIG, SIGUSR2);
  if (::getppid() != parent) ::kill(0, SIGKILL);
  const pid_t child = ::fork();
  if (child < 0) ::_exit(127);
  if (child == 0) {
    // the program: its folder, its output files, then exec (the handlers go back to default)
    if (workdir[0] != '\0' && ::chdir(workdir) != 0) ::_exit(127);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execve(path, argv, envp);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0)
    if (errno != EINTR) ::_exit(255);
  ::_exit(status_code(status));
}

}  // namespace

Process::Process(const Spawn& spawn) {
  if (spawn.argv.empty()) throw std::invalid_argument("Process: no program to start");
  // everything the child needs, made before the fork
  const std::string path = resolve(spawn.argv[0]);
  std::vector<std::string> args = spawn.argv;
  std::vector<std::string> env = environment(spawn.env);
  std::vector<char*> argv = pointers(args);
  std::vector<char*> envp = pointers(env);
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid_ == 0)
    supervise(parent, path.c_str(), argv.data(), envp.data(), spawn.workdir.c_str(), spawn.stdout_path.c_str(),
              spawn.stderr_path.c_str());
  ::setpgid(pid_, pid_);  // as the child does: whichever runs first
}

Process::~Process() {
  if (!status_) (void)stop(SIGKILL, std::chrono::seconds(5));
}

std::optional<int> Process::poll() {
  if (status_) return status_;
  // peek first: while the supervisor is an unreaped zombie its group id cannot be reused, so
  // whatever the program left behind in the group can be killed safely
  siginfo_t info{};
  if (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0 || info.si_pid == 0)
    return std::nullopt;
  ::kill(-pid_, SIGKILL);
  int status = 0;
  if (::waitpid(pid_, &status, 0) == pid_)
    status_ = status_code(status);
  else
    status_ = 255;
  return status_;
}

std::optional<int> Process::wait_for(std::chrono::duration<double> limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  for (;;) {
    if (auto s = poll()) return s;
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::optional<int> Process::stop(int first, std::chrono::duration<double> grace) {
  if (status_) return status_;
  ::kill(-pid_, first);
  if (first != SIGKILL) {
    if (auto s = wait_for(grace)) return s;
    ::kill(-pid_, SIGKILL);
  }
  return wait_for(std::chrono::seconds(10));
}

unsigned short free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error(std::string("no free port: ") + std::strerror(errno));
  return ntohs(a.sin_port);
}

bool listening(unsigned short port) {
  char want[8];
  std::snprintf(want, sizeof want, ":%04X", port);
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state;
      fields >> slot >> local >> remote >> state;
      if (state == "0A" && local.size() >= 5 && local.compare(local.size() - 5, 5, want) == 0) return true;
    }
  }
  return false;
}

}  // namespace gs::command
