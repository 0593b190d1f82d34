// The distributed run end to end: master, swaps and benchmark clients as real processes on
// loopback, checked against the in-process runner and for the robustness the issue asks for.
#include "master/master.hpp"

#include <catch2/catch.hpp>
#include <csignal>
#include <fstream>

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
  std::ofstream(c.dir + "/run.json") << R"({"timeouts": {"client_s": 5, "swap_s": 0.5, "master_s": 30}})";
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
