#include "common/command/command_objective.hpp"

#include <spdlog/fmt/fmt.h>
#include <unistd.h>
#include <bit>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/cluster/evaluation_failed.hpp"
#include "common/timing.hpp"

namespace gs::command {
namespace {

namespace fs = std::filesystem;
using clock = std::chrono::steady_clock;
using cluster::EvaluationFailed;

constexpr auto kPoll = std::chrono::milliseconds(20);

using timing::since;

std::optional<std::string> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the last `n` characters of a file, on one line, for a log
std::string tail(const fs::path& p, std::size_t n = 300) {
  std::string t = read_file(p).value_or("");
  if (t.size() > n) t = std::string("...") + t.substr(t.size() - n);
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  while (!t.empty() && t.back() == ' ') t.pop_back();
  return t.empty() ? "(nothing)" : t;
}

fs::path make_folder(const std::string& scratch, const char* prefix) {
  std::string base = scratch;
  if (base.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    base = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp");
  }
  std::string pattern = (fs::path(base) / (std::string(prefix) + "XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("command objective: cannot make a folder in " + base + ": " + std::strerror(errno));
  return pattern;
}

std::uint64_t mix(std::uint64_t x) {
  // splitmix64's finalizer
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// whether the {out} file holds a whole line (the number is written; the command may go on)
bool out_complete(const fs::path& out) {
  const auto t = read_file(out);
  return t && t->find('\n') != std::string::npos && t->find_first_not_of(" \t\r\n") != std::string::npos;
}

std::string exit_text(int status) {
  if (status == 127) return "could not be started (status 127: no such program, or no such working directory)";
  if (status > 128) return fmt::format("was killed by signal {} (status {})", status - 128, status);
  return fmt::format("exited with status {}", status);
}

}  // namespace

// a running server: its processes and its address
struct CommandObjective::Server {
  std::unique_ptr<Process> process;
  std::string host = "127.0.0.1";
  unsigned short port = 0;
  unsigned short mport = 0;
  fs::path folder;  // its log (and port file); removed with it when it is its own
  bool own_folder = false;
  std::string log;  // the log file
};

CommandObjective::CommandObjective(CommandConfig config, CommandContext context)
    : config_(std::move(config)), context_(std::move(context)) {
  if (!config_.base.empty()) base_ = read_params(config_.base, config_.format);
}

CommandObjective::~CommandObjective() {
  stop_server();
}

std::uint64_t CommandObjective::seed_of(std::span<const double> position) const {
  std::uint64_t h = mix(context_.run_seed);
  for (double x : position) h = mix(h ^ std::bit_cast<std::uint64_t>(x));
  return h & 0x7fffffffULL;  // a positive 31-bit number: any program reads it
}

void CommandObjective::start_server(const std::string& folder) {
  const ServerConfig& sc = *config_.server;
  auto s = std::make_unique<Server>();
  if (folder.empty()) {
    s->folder = make_folder(context_.scratch, "gs-server-");
    s->own_folder = true;
  } else {
    s->folder = folder;
  }
  s->log = (s->folder / "server.log").string();
  const auto start = clock::now();
  auto fail = [&](const std::string& why) {
    if (s->process) (void)s->process->stop(SIGINT, std::chrono::seconds(3));
    const std::string log = tail(s->log);
    if (s->own_folder && !config_.keep_files) fs::remove_all(s->folder);
    throw EvaluationFailed("server", "its server " + why + "; its log: " + log);
  };
  if (!sc.command) {
    // a gaitswarm-sim: ports from the system, told through its port file
    const std::string program = !sc.program.empty()            ? sc.program
                                : context_.sim_program.empty() ? "gaitswarm-sim"
                                                               : context_.sim_program;
    const fs::path port_file = s->folder / "sim.port";
    Spawn sp;
    sp.argv = {program, "--sync", "--agent-port", "0", "--monitor-port", "0", "--port-file", port_file.string()};
    sp.argv.insert(sp.argv.end(), sc.args.begin(), sc.args.end());
    sp.stdout_path = sp.stderr_path = s->log;
    s->process = std::make_unique<Process>(sp);
    for (;;) {
      if (const auto text = read_file(port_file)) {
        std::istringstream in(*text);
        unsigned p = 0, m = 0;
        if (in >> p >> m && p > 0 && m > 0) {
          s->port = static_cast<unsigned short>(p);
          s->mport = static_cast<unsigned short>(m);
          break;
        }
      }
      if (auto st = s->process->poll()) fail(program + " " + exit_text(*st));
      if (since(start) > sc.start_timeout_s) fail(fmt::format("did not start within {} s", sc.start_timeout_s));
      std::this_thread::sleep_for(kPoll);
    }
  } else {
    // any other server: free ports in its template, ready when both listen
    // NOTE: a port found free can be taken by another client before the server binds it; a
    // server that ends before it listens is started again on other ports (three tries)
    for (int attempt = 1;; ++attempt) {
      s->port = free_port();
      do s->mport = free_port();
      while (s->mport == s->port);
      const Values v{{"host", s->host},
                     {"port", std::to_string(s->port)},
                     {"mport", std::to_string(s->mport)},
                     {"seed", std::to_string(context_.run_seed)}};
      Spawn sp;
      sp.argv = fill_command(*sc.command, v, process_env(), "objective_config.server.command");
      sp.workdir = sc.workdir;
      sp.stdout_path = sp.stderr_path = s->log;
      s->process = std::make_unique<Process>(sp);
      std::optional<int> ended;
      while (!(listening(s->port) && listening(s->mport))) {
        if ((ended = s->process->poll())) break;
        if (since(start) > sc.start_timeout_s)
          fail(fmt::format("did not listen on ports {} and {} within {} s", s->port, s->mport, sc.start_timeout_s));
        std::this_thread::sleep_for(kPoll);
      }
      if (!ended) break;
      if (attempt == 3) fail(exit_text(*ended));
    }
  }
  server_ = std::move(s);
}

void CommandObjective::stop_server() {
  if (!server_) return;
  // SIGINT: rcssserver3d ignores SIGTERM; gaitswarm-sim takes either
  if (server_->process) (void)server_->process->stop(SIGINT, std::chrono::seconds(3));
  if (server_->own_folder && !config_.keep_files) {
    std::error_code ec;
    fs::remove_all(server_->folder, ec);
  }
  server_.reset();
}

CommandRun CommandObjective::run(std::span<const double> position) {
  if (position.size() != config_.names.size())
    throw std::invalid_argument(
        fmt::format("command objective: {} coordinates for {} parameters", position.size(), config_.names.size()));
  ++evaluations_;
  CommandRun r;
  const fs::path folder = make_folder(context_.scratch, "gs-eval-");
  r.folder = folder.string();
  const bool per_evaluation = config_.server && config_.server->per == ServerConfig::Per::evaluation;
  // whatever happens: the evaluation's server stops and its folder goes
  struct Cleanup {
    CommandObjective& o;
    const fs::path& folder;
    bool per_evaluation;
    ~Cleanup() {
      if (per_evaluation) o.stop_server();
      if (!o.config_.keep_files) {
        std::error_code ec;
        fs::remove_all(folder, ec);
      }
    }
  } cleanup{*this, folder, per_evaluation};

  // the params file
  const fs::path params = folder / config_.params_file;
  const fs::path out = folder / "out.txt";
  {
    std::ofstream f(params);
    f << format_params(base_, config_.names, std::vector<double>(position.begin(), position.end()), config_.format);
    if (!f) throw std::runtime_error("command objective: cannot write " + params.string());
  }

  // the server: a fresh one, the client's own (again, if it died), or the given address
  Values v{{"params", params.string()}, {"out", out.string()}, {"seed", std::to_string(seed_of(position))}};
  if (config_.server) {
    if (server_ && server_->process->poll()) stop_server();
    if (!server_) start_server(per_evaluation ? folder.string() : std::string());
    v["host"] = server_->host;
    v["port"] = std::to_string(server_->port);
    v["mport"] = std::to_string(server_->mport);
  } else {
    v["host"] = context_.host;
    v["port"] = std::to_string(context_.port);
    v["mport"] = std::to_string(context_.mport);
  }

  // the command
  const EnvLookup env = process_env();
  const std::string workdir =
      config_.workdir.empty() ? folder.string() : fill(config_.workdir, v, env, false, "objective_config.workdir");
  v["workdir"] = workdir;
  Spawn sp;
  sp.argv = fill_command(config_.command, v, env, "objective_config.command");
  sp.workdir = workdir;
  for (const auto& [name, value] : config_.env)
    sp.env[name] = fill(value, v, env, false, "objective_config.env." + name);
  sp.stdout_path = (folder / "stdout.txt").string();
  sp.stderr_path = (folder / "stderr.txt").string();
  const auto start = clock::now();
  Process p(sp);

  // until it ends, its fitness is in (then the rest of it is stopped), its time is up, or its server died
  std::optional<int> status;
  bool result_in = false;
  for (;;) {
    if ((status = p.poll())) break;
    if (config_.from == CommandConfig::From::out && out_complete(out)) {
      result_in = true;
      (void)p.stop(SIGTERM, std::chrono::seconds(2));
      break;
    }
    if (config_.server && server_->process->poll()) {
      (void)p.stop(SIGKILL, std::chrono::seconds(0));
      const std::string log = tail(server_->log);
      stop_server();
      throw EvaluationFailed("server", "the server died during the evaluation; its log: " + log);
    }
    if (since(start) > config_.time_limit_s) {
      (void)p.stop(SIGKILL, std::chrono::seconds(0));
      throw EvaluationFailed("timeout",
                             fmt::format("the command ran past its time limit of {} s and was killed; stderr: {}",
                                         config_.time_limit_s, tail(folder / "stderr.txt")));
    }
    std::this_thread::sleep_for(kPoll);
  }
  r.seconds = since(start);

  // its fitness
  if (!result_in && status && *status != 0)
    throw EvaluationFailed("exit", "the command " + exit_text(*status) + "; stderr: " + tail(folder / "stderr.txt"));
  const FitnessRead f = read_fitness(config_, read_file(out), read_file(folder / "stdout.txt").value_or(""));
  if (!f.value) throw EvaluationFailed(f.kind, f.reason + "; stderr: " + tail(folder / "stderr.txt"));
  r.fitness = *f.value;
  return r;
}

double CommandObjective::operator()(std::span<const double> position) {
  const double f = run(position).fitness;
  return config_.maximised ? -f : f;
}

std::string sibling_sim_program(const std::string& exe) {
  const fs::path dir = fs::path(exe).parent_path();
  for (const fs::path& p : {dir / "gaitswarm-sim", dir / ".." / "sim_server" / "gaitswarm-sim"}) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return fs::weakly_canonical(p, ec).string();
  }
  return "gaitswarm-sim";
}

}  // namespace gs::command
