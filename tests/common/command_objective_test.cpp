#include "common/command/command_objective.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/cluster/evaluation_failed.hpp"

using namespace gs::command;
using gs::cluster::EvaluationFailed;
using nlohmann::json;

namespace {

// the fake agent: reads the params file (name<TAB>value) and writes the sphere function of its
// values to {out}, as awk computes it (in doubles, in the file's order); {{ }} and $$ are the
// template's literal braces and dollars
constexpr const char* kSphere = R"(awk -F'\t' '{{s += $$2 * $$2}} END {{printf "%.17g\n", s}}' {params} > {out})";

CommandObjective objective(const std::string& config_text, CommandContext context = {}) {
  context.sim_program = GS_SIM_EXE;
  return CommandObjective(parse_command_config({"x0", "x1", "x2"}, json::parse(config_text)), context);
}

std::string config(const std::string& command, const std::string& more = "") {
  return R"({"command": )" + json(command).dump() + (more.empty() ? "" : ", " + more) + "}";
}

// the kind of EvaluationFailed that `f` throws ("" for none)
template <class F>
std::string failure_of(F f, std::string* reason = nullptr) {
  try {
    f();
  } catch (const EvaluationFailed& e) {
    if (reason) *reason = e.what();
    return e.kind();
  }
  return "";
}

// whether `pid` runs (a zombie waiting for its reaper does not), after up to a second to end
bool alive(pid_t pid) {
  for (int i = 0; i < 100; ++i) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (text.empty() || close == std::string::npos || close + 2 >= text.size() || text[close + 2] == 'Z') return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

pid_t read_pid(const std::string& path) {
  std::ifstream in(path);
  pid_t p = -1;
  in >> p;
  return p;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("gs-cmdobj-" + std::to_string(::getpid()) + "-" + name)).string();
}

}  // namespace

TEST_CASE("a fake agent reads its params file and reports a benchmark value", "[unit][command]") {
  auto o = objective(config(kSphere));
  const std::vector<double> x = {0.5, -2.0, 1.0 / 3.0};
  const CommandRun r = o.run(x);
  CHECK(r.fitness == 0.25 + 4.0 + (1.0 / 3.0) * (1.0 / 3.0));
  CHECK_FALSE(std::filesystem::exists(r.folder));  // removed after the run
  CHECK(o(x) == -r.fitness);                       // maximised by default: the core gets -fitness
  auto m = objective(config(kSphere, R"("sense": "minimised")"));
  CHECK(m(x) == r.fitness);
  // the same position has the same {seed}, another position another
  CHECK(o.seed_of(x) == o.seed_of(x));
  CHECK(o.seed_of(x) != o.seed_of(std::vector<double>{0.5, -2.0, 0.3}));
}

TEST_CASE("the fitness from a key of the command's last JSON line, with its environment and working directory",
          "[unit][command]") {
  const std::string dir = temp_path("wd");
  std::filesystem::create_directories(dir);
  auto o = objective(
      config(R"x(echo "not json"; printf '{{"F": %s, "pwd": "%s"}}\n' "$$LEVEL" "$$(pwd)")x",
             R"("fitness": {"from": "stdout", "key": "F"}, "env": {"LEVEL": "2.5"}, "workdir": ")" + dir + "\""));
  CHECK(o.run(std::vector<double>{0, 0, 0}).fitness == 2.5);
  // the placeholders of the params and out files are the evaluation's own
  auto p = objective(config("test -f {params} && test ! -e {out} && echo 1 > {out}"));
  CHECK(p.run(std::vector<double>{0, 0, 0}).fitness == 1.0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("failed evaluations are results: exit status, no number, garbage, NaN", "[unit][command]") {
  const std::vector<double> x = {1, 2, 3};
  std::string why;
  CHECK(failure_of([&] { objective(config("echo oops >&2; exit 3")).run(x); }, &why) == "exit");
  CHECK_THAT(why, Catch::Contains("status 3") && Catch::Contains("oops"));
  CHECK(failure_of([&] { objective(config("/nonexistent/agent")).run(x); }) == "exit");
  CHECK(failure_of([&] { objective(config(R"(["/nonexistent/agent", "{params}"])")).run(x); }, &why) == "exit");
  CHECK_THAT(why, Catch::Contains("could not be started"));
  CHECK(failure_of([&] { objective(config("true")).run(x); }) == "no_fitness");
  CHECK(failure_of([&] { objective(config("echo 12abc > {out}")).run(x); }) == "garbage");
  CHECK(failure_of([&] { objective(config("echo nan > {out}")).run(x); }) == "not_finite");
}

TEST_CASE("a hung command is killed with its whole process group at the time limit", "[unit][command]") {
  const std::string pids = temp_path("pids");
  // the shell and a child it started in the background: both must go
  auto o = objective(
      config("echo $$$$ > " + pids + "; sleep 30 & echo $$! >> " + pids + "; wait", R"("time_limit_s": 0.5)"));
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  CHECK(failure_of([&] { o.run(std::vector<double>{0, 0, 0}); }, &why) == "timeout");
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
  CHECK_THAT(why, Catch::Contains("time limit of 0.5 s"));
  std::ifstream in(pids);
  pid_t shell = -1, child = -1;
  in >> shell >> child;
  REQUIRE(shell > 0);
  REQUIRE(child > 0);
  CHECK_FALSE(alive(shell));
  CHECK_FALSE(alive(child));
  std::filesystem::remove(pids);
}

TEST_CASE("a command that keeps running after writing its fitness is stopped once the result is in",
          "[unit][command]") {
  const std::string pid = temp_path("pid");
  auto o = objective(config("echo 6.02 > {out}; sleep 30 & echo $$! > " + pid + "; wait", R"("time_limit_s": 20)"));
  const auto start = std::chrono::steady_clock::now();
  CHECK(o.run(std::vector<double>{0, 0, 0}).fitness == 6.02);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
  CHECK_FALSE(alive(read_pid(pid)));
  std::filesystem::remove(pid);
}

TEST_CASE("a client killed mid-evaluation leaves nothing running, not even its command's children", "[unit][command]") {
  const std::string pids = temp_path("killed");
  std::filesystem::remove(pids);
  // a child process stands for the client: it starts an evaluation that would hang, and is killed
  const pid_t client = ::fork();
  REQUIRE(client >= 0);
  // (its evaluation folder is left behind by the kill: it goes with the test's scratch folder)
  CommandContext context;
  context.scratch = temp_path("scratch");
  std::filesystem::create_directories(context.scratch);
  if (client == 0) {
    auto o = objective(config("sleep 30 & echo $$! > " + pids + "; wait", R"("time_limit_s": 60)"), context);
    try {
      o.run(std::vector<double>{0, 0, 0});
    } catch (...) {
    }
    ::_exit(0);
  }
  for (int i = 0; i < 500 && read_pid(pids) <= 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const pid_t sleeper = read_pid(pids);
  REQUIRE(sleeper > 0);
  CHECK(alive(sleeper));
  ::kill(client, SIGKILL);
  int status = 0;
  ::waitpid(client, &status, 0);
  CHECK_FALSE(alive(sleeper));
  std::filesystem::remove_all(context.scratch);
  std::filesystem::remove(pids);
}

TEST_CASE("a gaitswarm-sim of its own per evaluation, on ports the system picks", "[e2e][command]") {
  // the command sees both ports listening (from /proc/net/tcp) and reports the agent port
  const std::string check =
      R"(grep -qi ":$$(printf '%04X' {port}) .* 0A " /proc/net/tcp && grep -qi ":$$(printf '%04X' {mport}) .* 0A " /proc/net/tcp && echo {port} > {out})";
  auto o = objective(config(check, R"("server": {"per": "evaluation", "args": ["--sense-mypos"]})"));
  const auto a = static_cast<unsigned short>(o.run(std::vector<double>{0, 0, 0}).fitness);
  CHECK(a > 0);
  CHECK_FALSE(listening(a));  // stopped after the evaluation
  // two objectives at once never collide
  auto p = objective(config(check, R"("server": {"per": "evaluation"})"));
  double pa = 0, pb = 0;
  std::thread t([&] { pa = o.run(std::vector<double>{1, 0, 0}).fitness; });
  pb = p.run(std::vector<double>{2, 0, 0}).fitness;
  t.join();
  CHECK(pa != pb);
}

TEST_CASE("a server per client lives across evaluations and comes back after it died", "[e2e][command]") {
  const std::string check = R"(grep -qi ":$$(printf '%04X' {port}) .* 0A " /proc/net/tcp && echo {port} > {out})";
  // a real-server-like command template on free ports, killed by timeout(1) after 2 s
  const std::string server = std::string(R"("server": {"per": "client", "command": "exec timeout 2 )") + GS_SIM_EXE +
                             R"( --sync --agent-port {port} --monitor-port {mport}"})";
  auto o = objective(config(check, server));
  const double first = o.run(std::vector<double>{0, 0, 0}).fitness;
  CHECK(o.run(std::vector<double>{1, 0, 0}).fitness == first);
  // the server dies during a slow evaluation: that one fails, the next gets a new server
  auto slow = objective(config("sleep 5; echo 1 > {out}", server));
  std::string why;
  CHECK(failure_of([&] { slow.run(std::vector<double>{0, 0, 0}); }, &why) == "server");
  CHECK_THAT(why, Catch::Contains("died during the evaluation"));
  CHECK(failure_of([&] { o.run(std::vector<double>{2, 0, 0}); }) == "");
}

TEST_CASE("a server that does not start fails the evaluation", "[unit][command]") {
  auto o = objective(config(kSphere, R"("server": {"program": "/nonexistent/gaitswarm-sim", "start_timeout_s": 5})"));
  std::string why;
  CHECK(failure_of([&] { o.run(std::vector<double>{0, 0, 0}); }, &why) == "server");
  CHECK_THAT(why, Catch::Contains("could not be started"));
}
