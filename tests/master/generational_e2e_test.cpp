// pagmo2's algorithms through the distributed run: master, swaps and benchmark clients as real
// processes on loopback, one generation per round (ask in the swap, evaluate on the clients, tell
// in the swap), checked against pagmo2's own run and the in-process runner, and for kill/resume.
#include "master/master.hpp"

#include <catch2/catch.hpp>
#include <csignal>

#include "common/swarm/generational.hpp"
#include "tests/common/cluster_process.hpp"

using gs::test::ClusterRun;
using nlohmann::json;
namespace sw = gs::swarm;

namespace {

// pagmo2's own CMA-ES (our default settings, swarm 0's seed) from the run's initial population:
// `calls` evolve calls of `generations` generations; returns its champion
sw::PoolEntry pagmo_cmaes(const ClusterRun& c, unsigned calls, unsigned generations) {
  auto p = sw::default_params(sw::Algorithm::cmaes);
  p.particles = c.particles;
  p.seed = static_cast<std::uint64_t>(c.seed);
  p.max_iterations = c.iterations;
  const auto bench = sw::make_benchmark(c.objective, c.dim);
  sw::apply_ranges(p, bench);
  return sw::pagmo_reference(p, bench.function, calls, generations);
}

// no round lost or repeated, gBest never worse, the last round the run's last
void check_history(const ClusterRun& c, const std::vector<json>& h) {
  REQUIRE(!h.empty());
  for (std::size_t i = 0; i < h.size(); ++i) {
    CAPTURE(i, h[i].dump());
    CHECK(h[i]["round"].get<int>() == static_cast<int>(i) + 1);
    if (i > 0) {
      CHECK(h[i]["gbest_fitness"].get<double>() <= h[i - 1]["gbest_fitness"].get<double>());
      CHECK(h[i]["iteration"].get<int>() > h[i - 1]["iteration"].get<int>());
    }
  }
  CHECK(h.back()["iteration"].get<int>() == c.iterations);
  CHECK(h.back()["stop"] == "iterations");
}

// best.json is the reference's best, bit for bit, with its evaluations (or more: a late value
// of an earlier round still counts as an evaluation made)
void check_same(const ClusterRun& c, const sw::RunResult& ref, bool same_evaluations = true) {
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  CHECK(best["algorithm"] == c.algorithm);
  CHECK(best["fitness"].get<double>() == ref.best.fitness);
  CHECK(best["position"].get<std::vector<double>>() == ref.best.position);
  if (same_evaluations) CHECK(best["evaluations"].get<std::int64_t>() == ref.evaluations);
  else CHECK(best["evaluations"].get<std::int64_t>() >= ref.evaluations);
}

}  // namespace

TEST_CASE("a CMA-ES swarm asked and told through swap and clients is pagmo2's own run, bit for bit", "[e2e][generational]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("gen-cmaes-pagmo");
  c.algorithm = "cmaes";
  c.swarms = 1;
  c.particles = 6;
  c.dim = 4;  // k * D even: one evolve call of all generations draws the same normals as one a round
  c.period = 5;
  c.iterations = 25;
  c.use_algorithm_config();
  c.start_all();
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  CHECK_THAT(c.all_logs(), !Catch::Contains("warn  ["));
  check_history(c, c.history());
  // the in-process runner, pagmo's evolve called once a round, and one evolve of 25 generations
  check_same(c, c.reference());
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  for (const auto& [calls, generations] : {std::pair{25u, 1u}, std::pair{1u, 25u}}) {
    CAPTURE(calls, generations);
    const sw::PoolEntry own = pagmo_cmaes(c, calls, generations);
    CHECK(best["fitness"].get<double>() == own.fitness);
    CHECK(best["position"].get<std::vector<double>>() == own.position);
  }
  CHECK(c.history().back()["positions"] == 26 * 6);
  // the clients only evaluated: one fitness per individual and round
  CHECK_THAT(gs::test::read_text(c.dir + "/client0-0.log"), Catch::Contains("cmaes asks"));
  CHECK_THAT(gs::test::read_text(c.dir + "/swap0.log"), Catch::Contains("cmaes runs here, one generation of 6 a round"));
}

TEST_CASE("two SaDE swarms with best-individual migration give the in-process runner's result", "[e2e][generational]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("gen-sade-two");
  c.algorithm = "sade";
  c.algorithm_config = R"({"variant": 7})";
  c.particles = 7;
  c.period = 4;
  c.iterations = 22;
  c.use_algorithm_config();
  c.start_all();
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  check_history(c, c.history());
  check_same(c, c.reference());
  CHECK(c.history().size() == 6);  // t = 3, 7, 11, 15, 19 and 22
}

TEST_CASE("a CMA-ES run: master killed and resumed, a swap and a client killed and restarted, the uninterrupted result",
          "[e2e][generational]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("gen-cmaes-kill");
  c.algorithm = "cmaes";
  c.particles = 5;
  c.iterations = 60;
  c.delay_ms = 10;
  c.use_algorithm_config();
  c.start_all();

  // the master dies after three reports and is resumed from its checkpoint
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 3, 30.0));
  gs::test::kill_process(c.master);
  const json checkpoint = json::parse(gs::test::read_text(c.out() + "/checkpoint.json"));
  REQUIRE(checkpoint["states"].size() == 2);
  CHECK(checkpoint["states"][1]["algorithm"] == "cmaes");
  CHECK(checkpoint["states"][1]["round"] == checkpoint["iteration"].get<int>() + 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  c.start_master(true);

  // swarm 1's swap dies; a new one on its port takes the state of the last closed round
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 5, 30.0));
  gs::test::kill_process(c.swaps[1]);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  c.restart_swap(1, "-restarted");

  // a client of swarm 0 dies: its individuals go to the other clients
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 8, 30.0));
  gs::test::kill_process(c.clients[0][3]);
  REQUIRE(c.wait_all(90.0) == 0);
  CHECK(c.logged_errors().empty());
  const auto h = c.history();
  check_history(c, h);
  for (const auto& line : h) CHECK(line["swarms_reporting"] == json::array({0, 1}));
  CHECK_THAT(gs::test::read_text(c.dir + "/master1.log"), Catch::Contains("resuming"));
  CHECK_THAT(gs::test::read_text(c.dir + "/swap1-restarted.log"),
             Catch::Contains("joining it (restarted swap) with the cmaes state of round"));
  CHECK_THAT(gs::test::read_text(c.dir + "/swap0.log"), Catch::Contains("client 3 left"));
  // the restarted swap ran the rounds since the last report again from the same state, and the
  // lost client's individuals were evaluated by the others: nothing differs from the runner's run
  check_same(c, c.reference());
}

TEST_CASE("a hung client of a generational swarm: its individual goes to another client after client_s",
          "[e2e][generational]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("gen-hang");
  c.algorithm = "xnes";
  c.swarms = 1;
  c.particles = 4;
  c.iterations = 30;
  c.delay_ms = 10;
  c.use_algorithm_config({{"timeouts", {{"client_s", 0.3}, {"swap_s", 30}, {"master_s", 30}}}});
  c.start_all();
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 1, 30.0));
  ::kill(c.clients[0][2].pid, SIGSTOP);
  REQUIRE(gs::test::wait_lines(c.out() + "/history.jsonl", 3, 30.0));
  ::kill(c.clients[0][2].pid, SIGCONT);
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  check_history(c, c.history());
  CHECK_THAT(gs::test::read_text(c.dir + "/swap0.log"), Catch::Contains("client 2 did not send the fitness of individual"));
  // every individual was evaluated all the same: the run is the runner's (its late values count)
  check_same(c, c.reference(), false);
}

TEST_CASE("a run config with a bad algorithm or setting is refused with the key named", "[e2e][generational]") {
  const std::string dir = gs::test::fresh_dir("gen-refused");
  struct Case {
    const char* config;
    const char* says;
  };
  const Case cases[] = {
      {R"({"algorithm": "cmaez"})", "run config: algorithm: algorithm 'cmaez' is not one of"},
      {R"({"algorithm": "cmaes", "algorithm_config": {"sigma0": 3}})", "algorithm_config.sigma0 = 3 is out of range"},
      {R"({"algorithm": "sade", "algorithm_config": {"memory": false}})", "algorithm_config.memory is not a setting here"},
      {R"({"algorithm": "pso_gen", "c1": 1.2})", "run config: c1: a setting of clpso and pso; pso_gen takes its settings"},
      {R"({"algorithm": "cmaes", "particles": 3})", "particles = 3 is below cmaes's minimum population of 5"},
      {R"({"algorithm": "clpso", "algorithm_config": {"sigma0": 0.3}})", "clpso takes no algorithm_config"},
  };
  for (const auto& k : cases) {
    CAPTURE(k.config);
    std::ofstream(dir + "/run.json") << k.config;
    std::filesystem::remove(dir + "/master.log");
    auto p = gs::test::spawn({GS_MASTER_EXE, "--listen", "127.0.0.1:0", "--token", "t", "--out", dir + "/out", "--config",
                              dir + "/run.json"},
                             dir + "/master.log");
    CHECK(gs::test::wait_exit(p, 20.0) == 1);
    CHECK_THAT(gs::test::read_text(dir + "/master.log"), Catch::Contains(k.says));
  }
}
