#include "view/own_sim.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace gs::view {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// NOTE: a gait that falls at once ends its trial in about a second; a pause between trials keeps
// a failing child from spinning, and a first trial can take the simulator's start-up
constexpr auto kRestartPause = std::chrono::milliseconds(700);
constexpr auto kSimStartLimit = std::chrono::seconds(15);

// forks `args` with stdout to `out` and stderr to `err` (appended), in a process group of its own,
// killed when the view dies
pid_t spawn(const std::vector<std::string>& args, const std::string& out, const std::string& err) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the view died before prctl
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int e = err == out ? o : ::open(err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o >= 0) ::dup2(o, 1);
    if (e >= 0) ::dup2(e, 2);
    if (in >= 0) ::dup2(in, 0);
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s: %s\n", args[0].c_str(), std::strerror(errno));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

// ends a child's process group: SIGTERM, then SIGKILL after `grace`
void end_child(pid_t& pid, std::chrono::milliseconds grace) {
  if (pid <= 0) return;
  ::kill(-pid, SIGTERM);
  const auto end = std::chrono::steady_clock::now() + grace;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() >= end) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pid = -1;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the last non-empty line of a log, for saying why a child stopped
std::string last_line(const fs::path& path) {
  std::string text = read_text(path);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::size_t nl = text.rfind('\n');
  std::string line = nl == std::string::npos ? text : text.substr(nl + 1);
  if (line.size() > 300) line = line.substr(0, 300) + "…";
  return line;
}

std::string how_it_ended(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
                                  strsignal(WTERMSIG(status)) + ")";
  return "stopped";
}

}  // namespace

void OwnSimOptions::validate() const {
  if (gait.empty() == run_dir.empty()) throw std::invalid_argument("the own simulator needs a gait file or a run folder");
  if (!gait.empty() && !fs::is_regular_file(gait)) throw std::invalid_argument("--gait " + gait.string() + ": no such file");
  if (!run_dir.empty() && !fs::is_directory(run_dir))
    throw std::invalid_argument("--run " + run_dir.string() + ": no such folder");
  if (::access(sim_exe.c_str(), X_OK) != 0)
    throw std::invalid_argument("--sim-exe " + sim_exe.string() + " is not a program (build gaitswarm-sim, or name it)");
  if (::access(agent_exe.c_str(), X_OK) != 0)
    throw std::invalid_argument("--agent-exe " + agent_exe.string() + " is not a program (build gaitswarm-agent, or name it)");
  if (!(pace >= 0.1 && pace <= 100.0)) throw std::invalid_argument("--pace " + std::to_string(pace) + " must be in 0.1..100");
  if (!(duration >= 1.0 && duration <= 600.0))
    throw std::invalid_argument("--trial-duration " + std::to_string(duration) + " must be in 1..600 s");
  if (max_failures < 1) throw std::invalid_argument("max_failures must be at least 1");
}

fs::path sibling_program(const fs::path& self, const std::string& folder, const std::string& name) {
  const fs::path dir = self.parent_path();
  for (const fs::path& p : {dir.parent_path() / folder / name, dir / name}) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

void choose_ports(OwnSimOptions& o) {
  namespace ip = boost::asio::ip;
  boost::asio::io_context io;
  // both held at once so that they differ, then closed for the simulator
  ip::tcp::acceptor a(io, ip::tcp::endpoint(ip::address_v4::loopback(), 0));
  ip::tcp::acceptor m(io, ip::tcp::endpoint(ip::address_v4::loopback(), 0));
  o.agent_port = a.local_endpoint().port();
  o.monitor_port = m.local_endpoint().port();
}

std::optional<OwnTrial> parse_trial_result(const std::string& output, int trial) {
  std::istringstream in(output);
  std::optional<OwnTrial> result;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '{') continue;
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("F") || !j["F"].is_number() || !j.contains("speed") ||
        !j["speed"].is_number())
      continue;
    OwnTrial t;
    t.trial = trial;
    t.F = j["F"].get<double>();
    t.speed = j["speed"].get<double>();
    t.walked = j.value("walked", 0.0);
    t.fell = j.value("fell", false);
    result = t;
  }
  return result;
}

bool apply_publish_line(OwnState& s, const std::string& line) {
  const json j = json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("type")) return false;
  if (j["type"] == "tick") {
    if (j.contains("sim_time") && j["sim_time"].is_number()) s.sim_time = j["sim_time"].get<double>();
    return true;
  }
  if (j["type"] != "plan" || !j.contains("steps") || !j["steps"].is_array()) return false;
  s.plan.clear();
  // NOTE: the view starts one agent per trial, each of which numbers its trial 1: the view's own
  // count, when it has one, tells the plans apart
  s.plan_trial = s.trial > 0 ? s.trial : j.value("trial", 0);
  if (j.contains("sim_time") && j["sim_time"].is_number()) s.sim_time = j["sim_time"].get<double>();
  for (const auto& st : j["steps"]) {
    if (!st.is_object()) continue;
    PlannedStep p;
    p.left = st.value("foot", "") == "left";
    p.x = st.value("x", 0.0);
    p.y = st.value("y", 0.0);
    p.yaw = st.value("yaw", 0.0);
    p.land = st.value("land", 0.0);
    s.plan.push_back(p);
  }
  return true;
}

std::string own_frame(const OwnState& s) {
  json trials = json::array();
  for (const auto& t : s.trials)
    trials.push_back({{"trial", t.trial}, {"F", t.F}, {"speed", t.speed}, {"walked", t.walked}, {"fell", t.fell}});
  json steps = json::array();
  for (const auto& p : s.plan) steps.push_back({p.left ? "left" : "right", p.x, p.y, p.yaw, p.land});
  json f = {{"type", "own"},         {"gait", s.gait},         {"phase", s.phase},
            {"detail", s.detail},    {"trial", s.trial},       {"finished", s.finished},
            {"falls", s.falls},      {"trials", std::move(trials)}, {"plan", {{"trial", s.plan_trial}, {"steps", std::move(steps)}}}};
  f["sim_time"] = s.sim_time ? json(*s.sim_time) : json(nullptr);
  return f.dump();
}

OwnSim::OwnSim(OwnSimOptions options) : options_(std::move(options)) {
  options_.validate();
  fs::create_directories(options_.work_dir);
  state_.gait = gait_file().string();
  // the side channel starts empty: lines of an earlier view in the same folder are not ours
  std::ofstream(options_.work_dir / "agent-publish.jsonl", std::ios::trunc);
}

OwnSim::~OwnSim() { stop(); }

fs::path OwnSim::gait_file() const { return options_.gait.empty() ? options_.run_dir / "best.json" : options_.gait; }

void OwnSim::start_sim() {
  const fs::path port_file = options_.work_dir / "sim.port";
  std::error_code ec;
  fs::remove(port_file, ec);
  sim_.log = (options_.work_dir / "sim.log").string();
  sim_.pid = spawn({options_.sim_exe.string(), "--sync", "--sense-mypos", "--no-robot-collisions", "--bind", "127.0.0.1",
                    "--agent-port", std::to_string(options_.agent_port), "--monitor-port",
                    std::to_string(options_.monitor_port), "--port-file", port_file.string(), "--log-level", "warn"},
                   sim_.log, sim_.log);
  sim_up_ = false;
  sim_started_ = std::chrono::steady_clock::now();
}

void OwnSim::start_agent() {
  const fs::path gait = gait_file();
  std::error_code ec;
  if (!fs::is_regular_file(gait, ec)) {
    if (state_.phase != "waiting") {
      state_.phase = "waiting";
      state_.detail = "waiting for " + gait.string();
    }
    next_start_ = std::chrono::steady_clock::now() + kRestartPause;
    return;
  }
  // a run's best gait walks from the next trial on once the master replaces it
  const auto time = fs::last_write_time(gait, ec);
  if (!ec && state_.trial > 0 && time != gait_time_) state_.detail = "trial " + std::to_string(state_.trial + 1) + " walks the new " + gait.filename().string();
  gait_time_ = time;
  ++state_.trial;
  agent_.log = (options_.work_dir / ("agent-trial-" + std::to_string(state_.trial) + ".out")).string();
  fs::remove(agent_.log, ec);
  char duration[32], pace[32];
  std::snprintf(duration, sizeof duration, "%g", options_.duration);
  std::snprintf(pace, sizeof pace, "%g", options_.pace);
  agent_.pid = spawn({options_.agent_exe.string(), "trial", "--gait", gait.string(), "--json", "--host", "127.0.0.1",
                      "--port", std::to_string(options_.agent_port), "--monitor-port",
                      std::to_string(options_.monitor_port), "--duration", duration, "--publish",
                      (options_.work_dir / "agent-publish.jsonl").string(), "--pace", pace, "--log-level", "warn"},
                     agent_.log, (options_.work_dir / "agent.log").string());
  state_.phase = "walking";
}

void OwnSim::fail(const std::string& what) {
  ++failures_;
  if (failures_ >= options_.max_failures) {
    state_.phase = "stopped";
    state_.detail = what + "; stopped after " + std::to_string(failures_) + " failures in a row (logs in " +
                    options_.work_dir.string() + ")";
    end_child(agent_.pid, std::chrono::milliseconds(2000));
    end_child(sim_.pid, std::chrono::milliseconds(2000));
    stopped_ = true;
    return;
  }
  state_.phase = "restarting";
  state_.detail = what + "; starting again";
  next_start_ = std::chrono::steady_clock::now() + kRestartPause;
}

void OwnSim::on_agent_exit(int status) {
  const int trial = state_.trial;
  const auto result = parse_trial_result(read_text(agent_.log), trial);
  agent_.pid = -1;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && result) {
    failures_ = 0;
    state_.trials.push_back(*result);
    while (state_.trials.size() > 20) state_.trials.pop_front();
    ++state_.finished;
    if (result->fell) ++state_.falls;
    next_start_ = std::chrono::steady_clock::now();
    return;
  }
  const std::string why = last_line(options_.work_dir / "agent.log");
  fail("the agent " + how_it_ended(status) + " in trial " + std::to_string(trial) + (why.empty() ? "" : ": " + why));
}

void OwnSim::on_sim_exit(int status) {
  sim_.pid = -1;
  sim_up_ = false;
  // the agent lost its server: it is ended and the trial walks again on a new simulator
  end_child(agent_.pid, std::chrono::milliseconds(2000));
  const std::string why = last_line(sim_.log);
  fail("the simulator " + how_it_ended(status) + (why.empty() ? "" : ": " + why));
}

bool OwnSim::poll() {
  if (stopped_) return false;
  const OwnState before = state_;
  bool changed = false;
  int status = 0;
  // the children that ended since the last poll
  if (agent_.pid > 0 && ::waitpid(agent_.pid, &status, WNOHANG) == agent_.pid) on_agent_exit(status);
  if (!stopped_ && sim_.pid > 0 && ::waitpid(sim_.pid, &status, WNOHANG) == sim_.pid) on_sim_exit(status);
  if (stopped_) return true;
  const auto now = std::chrono::steady_clock::now();
  // the simulator: started, then up once its port file is there
  if (sim_.pid <= 0 && now >= next_start_) start_sim();
  if (sim_.pid > 0 && !sim_up_) {
    std::error_code ec;
    if (fs::exists(options_.work_dir / "sim.port", ec)) {
      sim_up_ = true;
      next_start_ = now;
    } else if (now - sim_started_ > kSimStartLimit) {
      end_child(sim_.pid, std::chrono::milliseconds(2000));
      fail("the simulator did not open its ports within 15 s: " + last_line(sim_.log));
      return true;
    }
  }
  // the next trial
  if (sim_up_ && agent_.pid <= 0 && now >= next_start_) start_agent();
  changed = read_channel() || changed;
  return changed || before.phase != state_.phase || before.detail != state_.detail || before.trial != state_.trial ||
         before.finished != state_.finished;
}

bool OwnSim::read_channel() {
  const fs::path path = options_.work_dir / "agent-publish.jsonl";
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size <= channel_offset_) return false;
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(channel_offset_));
  std::string chunk(static_cast<std::size_t>(size - channel_offset_), '\0');
  in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  chunk.resize(static_cast<std::size_t>(in.gcount()));
  channel_offset_ += chunk.size();
  channel_partial_ += chunk;
  bool changed = false;
  std::size_t start = 0;
  for (std::size_t nl; (nl = channel_partial_.find('\n', start)) != std::string::npos; start = nl + 1)
    changed = apply_publish_line(state_, channel_partial_.substr(start, nl - start)) || changed;
  channel_partial_.erase(0, start);
  return changed;
}

void OwnSim::stop() {
  end_child(agent_.pid, std::chrono::milliseconds(2000));
  end_child(sim_.pid, std::chrono::milliseconds(2000));
  if (!stopped_) {
    stopped_ = true;
    state_.phase = "stopped";
  }
}

}  // namespace gs::view
