// The distributed run end to end: master, swaps and benchmark clients as real processes on
// loopback, checked against the in-process runner and for the robustness the issue asks for.
#include "master/master.hpp"

#include <catch2/catch.hpp>
#include <csignal>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/cluster/messaging.hpp"
#include "common/net/blocking_client.hpp"
#include "tests/common/cluster_process.hpp"

using gs::test::ClusterRun;
using nlohmann::json;

namespace {

// no round lost or repeated, the last one is the runner's, gBest never worse
void check_history(const ClusterRun& c, const std::vector<json>& h) {
  REQUIRE(!h.empty());
  for (std::size_t i = 0; i < h.size(); ++i) {
    CAPTURE(i, h[i].dump());
    CHECK(h[i]["round"].get<int>() == static_cast<int>(i) + 1);
    for (const char* key : {"round", "evaluations", "gbest_fitness", "gbest_position", "lbest_fitness", "seconds",
                            "lbest_position", "master_wait_seconds", "swap_wait_seconds", "swap_fitness_seconds"})
      CHECK(h[i].contains(key));
    CHECK(h[i]["lbest_fitness"].size() == static_cast<std::size_t>(c.swarms));
    CHECK(h[i]["quantity"] == "f");
    CHECK(h[i]["sense"] == "minimised");
    CHECK(h[i]["positions"].get<long>() == h[i]["evaluations"].get<long>() + h[i]["out_of_range"].get<long>());
    if (i > 0) {
      CHECK(h[i]["gbest_fitness"].get<double>() <= h[i - 1]["gbest_fitness"].get<double>());
      CHECK(h[i]["evaluations"].get<long>() >= h[i - 1]["evaluations"].get<long>());
      CHECK(h[i]["iteration"].get<int>() > h[i - 1]["iteration"].get<int>());
    }
  }
  CHECK(h.back()["iteration"].get<int>() == c.iterations);
  CHECK(h.back()["stop"] == "iterations");
}

}  // namespace

TEST_CASE("the distributed run gives the in-process runner's result bit for bit", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-same");
  c.start_all();
  std::vector<int> others;
  REQUIRE(c.wait_all(60.0, &others) == 0);
  for (int r : others) CHECK(r == 0);
  CHECK(c.logged_errors().empty());
  CHECK_THAT(c.all_logs(), !Catch::Contains("warn  ["));  // a clean run warns of nothing

  const auto ref = c.reference();
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  CHECK(best["fitness"].get<double>() == ref.best.fitness);
  CHECK(best["position"].get<std::vector<double>>() == ref.best.position);
  CHECK(best["evaluations"].get<std::int64_t>() == ref.evaluations);
  const auto h = c.history();
  check_history(c, h);
  // reports at t = 4, 9, 14, 19 and the last round 20
  CHECK(h.size() == 5);
  CHECK(h.back()["evaluations"].get<std::int64_t>() == ref.evaluations);
  CHECK(h.back()["gbest_fitness"].get<double>() == ref.best.fitness);
  // every position of rounds 0-20 of 2 x 4 particles is either evaluated or out of range
  CHECK(h.back()["out_of_range"].get<std::int64_t>() == ref.out_of_range);
  CHECK(h.back()["positions"] == 21 * 2 * 4);
  CHECK(best["quantity"] == "f");
  CHECK(best["sense"] == "minimised");
}

TEST_CASE("one swarm: the swap still reports every P rounds and the run matches the runner", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-one");
  c.swarms = 1;
  c.particles = 3;
  c.period = 4;
  c.iterations = 10;
  c.objective = "sphere";
  c.dim = 3;
  c.start_all();
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  const auto ref = c.reference();
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  CHECK(best["fitness"].get<double>() == ref.best.fitness);
  const auto h = c.history();
  check_history(c, h);
  CHECK(h.size() == 3);  // t = 3, 7, 10
}

TEST_CASE("a client killed mid-run: the swap goes on and the restarted client rejoins", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-kill-client");
  c.iterations = 40;
  c.delay_ms = 10;
  c.start_all();
  // kill client 2 of swarm 1 once two report rounds are in, restart it a little later
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 2, 30.0));
  gs::test::kill_process(c.clients[1][2]);
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 3, 30.0));
  c.clients[1][2] = c.start_client(1, 2, "-again");
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  const auto h = c.history();
  check_history(c, h);
  CHECK(h.size() == 9);  // t = 4, 9, ..., 39 and 40
  const std::string swap_log = gs::test::read_text(c.dir + "/swap1.log");
  CHECK_THAT(swap_log, Catch::Contains("client 2 left"));
  CHECK_THAT(gs::test::read_text(c.dir + "/client1-2-again.log"), Catch::Contains("rejoined at round"));
  // the evaluations of swarm 1 fall short of a full run by the rounds client 2 missed
  const auto ref = c.reference();
  CHECK(h.back()["evaluations"].get<std::int64_t>() < ref.evaluations);
}

TEST_CASE("the master killed and resumed: no round lost or repeated, the same result", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-kill-master");
  c.iterations = 40;
  c.delay_ms = 10;
  c.start_all();
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 3, 30.0));
  gs::test::kill_process(c.master);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  c.start_master(true);
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  const auto h = c.history();
  check_history(c, h);
  CHECK(h.size() == 9);
  CHECK_THAT(gs::test::read_text(c.dir + "/master1.log"), Catch::Contains("resuming"));
  // the swaps waited and sent their lBest again: the run is the uninterrupted one
  const auto ref = c.reference();
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  CHECK(best["fitness"].get<double>() == ref.best.fitness);
  CHECK(best["position"].get<std::vector<double>>() == ref.best.position);
  CHECK(h.back()["evaluations"].get<std::int64_t>() == ref.evaluations);
  // the rate of each line is its evaluations over the wall time since the line before, also for
  // the first line after the resume (which had counted from the restart only, overstating it)
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double dt = h[k]["wall_time"].get<double>() - h[k - 1]["wall_time"].get<double>();
    const auto de = h[k]["evaluations"].get<std::int64_t>() - h[k - 1]["evaluations"].get<std::int64_t>();
    REQUIRE(dt > 0.0);
    CHECK(h[k]["rate_per_minute"].get<double>() == Approx(60.0 * static_cast<double>(de) / dt).epsilon(0.01));
  }
}

TEST_CASE("a swap killed and restarted mid-run joins at the master's round, its clients' pbests rebuild its pool", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-restart-swap");
  c.iterations = 60;
  c.delay_ms = 10;
  c.start_all();
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 3, 30.0));
  // swarm 1's swap dies (its clients live on and retry); a new one starts on the same port
  gs::test::kill_process(c.swaps[1]);
  const auto before = c.history();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  c.restart_swap(1, "-restarted");
  REQUIRE(c.wait_all(90.0) == 0);
  CHECK(c.logged_errors().empty());
  const auto h = c.history();
  check_history(c, h);
  // both swarms reported in every round, the restarted one too
  for (const auto& line : h) CHECK(line["swarms_reporting"] == json::array({0, 1}));
  // it joined at the round after the master's last closed one, not at round 0
  const std::string log = gs::test::read_text(c.dir + "/swap1-restarted.log");
  CHECK_THAT(log, Catch::Contains("joining it (restarted swap)") && Catch::Contains("pool rebuilt at round"));
  CHECK_THAT(log, !Catch::Contains("swarm 1 round 0:"));
  // nothing the swarm had found was lost: its clients' held pbests came back, so its lbest in the
  // next report is no worse than its last one before the kill (a fresh pool would start at +inf)
  const std::size_t k = before.size();
  REQUIRE(h.size() > k);
  CHECK(h[k]["lbest_fitness"][1].get<double>() <= before.back()["lbest_fitness"][1].get<double>());
  for (int j = 0; j < c.particles; ++j)
    CHECK_THAT(gs::test::read_text(c.dir + "/client1-" + std::to_string(j) + ".log"),
               Catch::Contains("resyncs a restarted swap") && Catch::Contains("with its pbest"));
}

TEST_CASE("a hung client misses its deadline, the swap goes on, and it catches up when it wakes", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-hang-client");
  c.iterations = 40;
  c.delay_ms = 10;
  std::ofstream(c.dir + "/run.json") << R"({"timeouts": {"client_s": 0.3, "swap_s": 30, "master_s": 30}})";
  c.extra_master = {"--config", c.dir + "/run.json"};
  c.start_all();
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 2, 30.0));
  ::kill(c.clients[0][1].pid, SIGSTOP);
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 4, 30.0));
  ::kill(c.clients[0][1].pid, SIGCONT);
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  check_history(c, c.history());
  const std::string swap_log = gs::test::read_text(c.dir + "/swap0.log");
  CHECK_THAT(swap_log, Catch::Contains("client 1 did not send its pbest of round"));
  // it was not waited for again while it slept: the rounds after the first miss took no 0.3 s each
  CHECK(c.history().back()["seconds"].get<double>() < 20.0);
}

TEST_CASE("a swap that dies is waited for, then the master goes on with the others", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-kill-swap");
  c.iterations = 40;
  c.delay_ms = 10;
  // NOTE: swap_s also bounds the first round, clients starting included: 0.5 s failed on a loaded machine
  std::ofstream(c.dir + "/run.json") << R"({"timeouts": {"client_s": 5, "swap_s": 3, "master_s": 30}})";
  c.extra_master = {"--config", c.dir + "/run.json"};
  c.start_all();
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 2, 30.0));
  // swarm 1 goes away with its clients
  gs::test::kill_process(c.swaps[1]);
  for (auto& p : c.clients[1]) gs::test::kill_process(p);
  REQUIRE(gs::test::wait_exit(c.master, 60.0) == 0);
  gs::test::kill_process(c.swaps[1]);
  for (auto& p : c.swaps) (void)gs::test::wait_exit(p, 10.0);
  for (auto& p : c.clients[0]) CHECK(gs::test::wait_exit(p, 10.0) == 0);
  CHECK(c.logged_errors().empty());
  const auto h = c.history();
  check_history(c, h);
  CHECK(h.back()["lbest_fitness"][1].is_null());
  CHECK(h.back()["swarms_reporting"] == json::array({0}));
  CHECK_THAT(gs::test::read_text(c.dir + "/master0.log"), Catch::Contains("swarm 1 sent no lbest of round"));
}

namespace {

// one swap played by the test: its hello and the params, then the lBests it is told to send
struct FakeSwap {
  std::unique_ptr<gs::net::BlockingClient> link;
  std::string token;

  void join(const std::string& port, int swarm) {
    link = std::make_unique<gs::net::BlockingClient>("127.0.0.1", static_cast<unsigned short>(std::stoi(port)),
                                                     std::chrono::seconds(3));
    gs::cluster::send(*link, token, gs::proto::Hello{gs::proto::Role::swap, swarm, 0}, std::chrono::seconds(3));
  }
  gs::proto::ClusterBody next() { return gs::cluster::receive(*link, token, std::chrono::seconds(20)).body; }
  void report(const gs::proto::LBest& lb) { gs::cluster::send(*link, token, lb, std::chrono::seconds(3)); }
};

// kills the processes it holds when the test ends, however it ends
struct Reaper {
  std::vector<gs::test::Process*> held;
  ~Reaper() {
    for (auto* p : held) gs::test::kill_process(*p);
  }
};

}  // namespace

namespace {

// a history line as the first master wrote it (format version 1, 2026-12-13): the core's values
// (-F) in gbest_fitness and lbest_fitness, gbest_F = F beside them, no sense, no counts of
// positions out of range or failed
json history_line_v1(json h) {
  for (const char* key : {"format", "quantity", "sense", "out_of_range", "positions", "failed", "failed_total"}) h.erase(key);
  h["gbest_F"] = h["gbest_fitness"];
  h["gbest_fitness"] = -h["gbest_fitness"].get<double>();
  for (auto& f : h["lbest_fitness"]) f = -f.get<double>();
  return h;
}

// run_dir's checkpoint.json and history.jsonl written back as the first master's (version 1)
void write_back_as_version_1(const std::string& out) {
  json c = json::parse(gs::test::read_text(out + "/checkpoint.json"));
  for (const char* key : {"format", "quantity", "sense", "out_of_range", "failed"}) c.erase(key);
  c["version"] = 1;
  c["gbest"]["fitness"] = -c["gbest"]["fitness"].get<double>();
  c["best"]["fitness"] = -c["best"]["fitness"].get<double>();
  c["history_line"] = history_line_v1(c["history_line"]);
  std::ofstream(out + "/checkpoint.json") << c.dump() << "\n";
  std::istringstream in(gs::test::read_text(out + "/history.jsonl"));
  std::string text;
  for (std::string line; std::getline(in, line);) text += history_line_v1(json::parse(line)).dump() + "\n";
  std::ofstream(out + "/history.jsonl") << text;
}

}  // namespace

TEST_CASE("a walk run speaks of F, maximised, in every record and log line, also after a resume", "[e2e][cluster]") {
  using namespace gs::proto;
  // resumed from today's checkpoint, or from one of format version 1 (its values minimised), which
  // the master converts: the same run, F 1.75, with what version 1 did not count unknown
  const bool from_version_1 = GENERATE(false, true);
  CAPTURE(from_version_1);
  const std::string dir = gs::test::fresh_dir("cluster-walk-sense");
  const std::string out = dir + "/out";
  std::ofstream(dir + "/walk.json") << R"({"objective": "walk_forward", "swarms": 2, "particles": 4,
    "migration_period": 5, "iterations": 9, "stop": {"wall_seconds": 1000},
    "parameters": [{"name": "Ds", "lower": 0.04, "upper": 0.12}, {"name": "Ts", "lower": 0.15, "upper": 0.3}]})";
  const std::string token = "walk-token";
  auto start = [&](const std::string& listen, bool resume, int n) {
    std::vector<std::string> a = {GS_MASTER_EXE, "--listen", "127.0.0.1:" + listen, "--token", token, "--port-file",
                                  dir + "/master.port"};
    if (resume) a.insert(a.end(), {"--resume", out});
    else a.insert(a.end(), {"--config", dir + "/walk.json", "--out", out});
    std::filesystem::remove(dir + "/master.port");
    auto p = gs::test::spawn(a, dir + "/master" + std::to_string(n) + ".log");
    return std::make_pair(p, gs::test::wait_port(dir + "/master.port"));
  };
  auto [master, port] = start("0", false, 0);
  Reaper reaper{{&master}};
  const std::vector<double> x{0.08, 0.2};
  FakeSwap swaps[2] = {{nullptr, token}, {nullptr, token}};
  for (int s = 0; s < 2; ++s) swaps[s].join(port, s);
  for (auto& sw : swaps) {
    REQUIRE(std::holds_alternative<Params>(sw.next()));
    // then where the run stands: at its start
    const auto r = sw.next();
    REQUIRE(std::holds_alternative<Resume>(r));
    CHECK(std::get<Resume>(r) == Resume{0, 0, 0});
  }

  // round 1 covers rounds 0-4 of 2 swarms x 4 particles: 40 positions, 37 evaluated. The wire
  // carries the core's values, -F
  // swarm 0's lBest carries its walk's measures (its client's trial walked 0.71 m/s)
  swaps[0].report(LBest{0, 4, x, -1.75, 18, 0.1, 0.2, 2, 0, "", {{"speed", 0.71}, {"falls", 0.0}}});
  swaps[1].report(LBest{1, 4, x, -1.5, 19, 0.1, 0.2, 1});
  auto g0 = swaps[0].next();
  auto g1 = swaps[1].next();
  REQUIRE(std::holds_alternative<GBest>(g0));
  REQUIRE(std::holds_alternative<GBest>(g1));
  CHECK(std::get<GBest>(g0).fitness == -1.75);

  // the master dies and is resumed on the same port; the swaps say hello again
  gs::test::kill_process(master);
  if (from_version_1) write_back_as_version_1(out);
  auto [resumed, port2] = start(port, true, 1);
  reaper.held.push_back(&resumed);
  CHECK(port2 == port);
  for (int s = 0; s < 2; ++s) swaps[s].join(port, s);
  for (int s = 0; s < 2; ++s) {
    REQUIRE(std::holds_alternative<Params>(swaps[s].next()));
    // after round 1 (iterations 0-4): the next round is 5, with each swarm's counts of round 1
    const auto r = swaps[s].next();
    REQUIRE(std::holds_alternative<Resume>(r));
    // (a version 1 checkpoint counted no positions out of range: they start again from 0)
    if (from_version_1) CHECK(std::get<Resume>(r) == (s == 0 ? Resume{5, 18, 0} : Resume{5, 19, 0}));
    else CHECK(std::get<Resume>(r) == (s == 0 ? Resume{5, 18, 2} : Resume{5, 19, 1}));
  }
  // the last round (9) is worse: gBest stays the checkpoint's F = 1.75
  swaps[0].report(LBest{0, 9, x, -1.6, 36, 0.1, 0.2, 4});
  swaps[1].report(LBest{1, 9, x, -1.5, 38, 0.1, 0.2, 2});
  CHECK(std::holds_alternative<Stop>(swaps[0].next()));
  CHECK(std::holds_alternative<Stop>(swaps[1].next()));
  REQUIRE(gs::test::wait_exit(resumed, 20.0) == 0);

  // the history: F as it is, named, with the positions not evaluated
  std::vector<json> h;
  {
    std::istringstream in(gs::test::read_text(out + "/history.jsonl"));
    for (std::string line; std::getline(in, line);) h.push_back(json::parse(line));
  }
  REQUIRE(h.size() == 2);
  for (const auto& r : h) {
    // the resumed master rewrote the older lines in today's version
    CHECK(r["format"] == json{{"name", "gaitswarm.history"}, {"version", 3}});
    CHECK(r["quantity"] == "F");
    CHECK(r["sense"] == "maximised");
    CHECK(r["gbest_fitness"] == 1.75);
    CHECK(r["gbest_F"] == 1.75);
    // gBest's speed, kept over the resume (the checkpoint holds it; round 2's lBests carry none)
    CHECK(r["gbest_speed"] == 0.71);
  }
  CHECK(h[0]["lbest_fitness"] == json::array({1.75, 1.5}));
  CHECK(h[0]["evaluations"] == 37);
  if (from_version_1) {
    CHECK(h[0]["out_of_range"].is_null());  // not counted by version 1
    CHECK(h[0]["positions"].is_null());
  } else {
    CHECK(h[0]["out_of_range"] == 3);
    CHECK(h[0]["positions"] == 40);
  }
  CHECK(h[0]["gbest_change"].is_null());
  CHECK(h[1]["lbest_fitness"] == json::array({1.6, 1.5}));
  CHECK(h[1]["evaluations"] == 74);
  CHECK(h[1]["out_of_range"] == 6);
  CHECK(h[1]["positions"] == 80);  // 2 x 4 x rounds 0-9
  CHECK(h[1]["gbest_change"] == 0.0);
  const json best = json::parse(gs::test::read_text(out + "/best.json"));
  CHECK(best["quantity"] == "F");
  CHECK(best["sense"] == "maximised");
  CHECK(best["fitness"] == 1.75);
  CHECK_FALSE(best.contains("minimised"));
  CHECK(best["gait"]["Ds"] == 0.08);
  CHECK(best["speed"] == 0.71);
  CHECK(best["measures"] == json{{"falls", 0.0}, {"speed", 0.71}});
  CHECK(best["format"] == json{{"name", "gaitswarm.best"}, {"version", 3}});
  const json checkpoint = json::parse(gs::test::read_text(out + "/checkpoint.json"));
  CHECK(checkpoint["format"] == json{{"name", "gaitswarm.checkpoint"}, {"version", 3}});
  CHECK(checkpoint["sense"] == "maximised");
  CHECK(checkpoint["best"]["fitness"] == 1.75);

  // the log lines: F, never the core's -F
  const std::string log0 = gs::test::read_text(dir + "/master0.log");
  const std::string log1 = gs::test::read_text(dir + "/master1.log");
  CHECK_THAT(log0, Catch::Contains("objective walk_forward: F, maximised"));
  // the round line: the rounds and the minutes of the wall-time budget, gBest's F and speed
  CHECK_THAT(log0, Catch::Contains("round 1 (iterations 0-4 of 9, "));
  CHECK_THAT(log0, Catch::Contains(" of 16.67 min): 37 evaluations of 40 positions (3 out of the search "
                                   "range, not evaluated, as in CLPSO), lbest F [1.75 1.5], gbest F 1.75 (0.710 m/s) (first report)"));
  CHECK_THAT(log1, Catch::Contains("best F 1.75"));
  CHECK_THAT(log1, Catch::Contains("round 2 (iterations 5-9 of 9, "));
  CHECK_THAT(log1, Catch::Contains(" of 16.67 min): 74 evaluations of 80 positions"));
  CHECK_THAT(log1, Catch::Contains("gbest F 1.75 (0.710 m/s) (no improvement)"));
  CHECK_THAT(log0 + log1, !Catch::Contains("-1.75") && !Catch::Contains("-1.6"));
}

TEST_CASE("30-D Rastrigin, 2 swarms x 10 clients, 200 rounds: still the runner's result", "[e2e][cluster][long]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-long");
  c.particles = 10;
  c.period = 10;
  c.iterations = 200;
  c.dim = 30;
  c.start_all();
  REQUIRE(c.wait_all(300.0) == 0);
  CHECK(c.logged_errors().empty());
  const auto ref = c.reference();
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  CHECK(best["fitness"].get<double>() == ref.best.fitness);
  CHECK(best["position"].get<std::vector<double>>() == ref.best.position);
  check_history(c, c.history());
}

TEST_CASE("the master's --resume refuses a checkpoint of a newer format version, or a file that is no checkpoint, naming both", "[unit]") {
  const std::string dir = gs::test::fresh_dir("resume-refused");
  gs::master::MasterOptions options;
  options.out_dir = dir;
  options.token = "t";
  options.resume = true;
  const std::string path = dir + "/checkpoint.json";
  std::ofstream(path) << R"({"format": {"name": "gaitswarm.checkpoint", "version": 4}, "round": 3})";
  CHECK_THROWS_WITH(gs::master::Master(options),
                    "--resume: " + path + ": gaitswarm.checkpoint version 4 is newer than this program reads "
                    "gaitswarm.checkpoint versions 1-3 (written by a newer gaitswarm?)");
  // a best.json copied over the checkpoint
  std::ofstream(path, std::ios::trunc) << R"({"format": {"name": "gaitswarm.best", "version": 3}, "position": []})";
  CHECK_THROWS_WITH(gs::master::Master(options), Catch::Contains(path + ": a gaitswarm.best record, not gaitswarm.checkpoint"));
  // an unversioned file that is no checkpoint
  std::ofstream(path, std::ios::trunc) << R"({"round": 3})";
  CHECK_THROWS_WITH(gs::master::Master(options), Catch::Contains("not a gaitswarm.checkpoint record"));
  std::filesystem::remove_all(dir);
}
