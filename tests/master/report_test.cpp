#include "master/report.hpp"

#include <catch2/catch.hpp>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/swarm/exchange.hpp"

using gs::cluster::Sense;
using nlohmann::json;

TEST_CASE("a walk reports F, maximised, and a benchmark f, minimised", "[unit][master]") {
  const Sense walk = gs::cluster::sense_of("walk_forward");
  const Sense bench = gs::cluster::sense_of("rot_rastrigin");
  CHECK(walk.quantity == "F");
  CHECK(walk.maximised);
  CHECK(bench.quantity == "f");
  CHECK_FALSE(bench.maximised);
  // the core minimises -F: a core value of -1.75 is F = 1.75; f is the core value itself
  CHECK(gs::master::reported(-1.75, walk) == json(1.75));
  CHECK(gs::master::reported(-1.75, bench) == json(-1.75));
  CHECK(gs::master::reported(std::numeric_limits<double>::infinity(), walk).is_null());
  // and back again, as a resumed master reads its checkpoint
  CHECK(gs::master::core_of(json(1.75), walk) == -1.75);
  CHECK(gs::master::core_of(json(3.5), bench) == 3.5);
  CHECK(gs::master::core_of(json(nullptr), walk) == std::numeric_limits<double>::infinity());
  json record;
  gs::master::name_sense(record, walk);
  CHECK(record == json{{"quantity", "F"}, {"sense", "maximised"}});
  gs::master::name_sense(record, bench);
  CHECK(record == json{{"quantity", "f"}, {"sense", "minimised"}});
}

TEST_CASE("the log says how many positions were not evaluated and why", "[unit][master]") {
  // the new user's run: 40 rounds of 8 particles, 23 positions outside the search range
  CHECK(gs::master::evaluations_text(297, 23) ==
        "297 evaluations of 320 positions (23 out of the search range, not evaluated, as in CLPSO)");
  CHECK(gs::master::evaluations_text(320, 0) == "320 evaluations");
}

TEST_CASE("the first report has no improvement to speak of", "[unit][master]") {
  const double none = std::numeric_limits<double>::infinity();
  CHECK(gs::master::change_text(none, -1.75) == "first report");
  CHECK(gs::master::change_text(-1.75, -2.0) == "improved by 0.25");
  CHECK(gs::master::change_text(-1.75, -1.75) == "no improvement");
  // round 1 of the new user's run covers the swaps' rounds 0 to 4, of 40
  CHECK(gs::master::iterations_text(0, 4, 40) == "iterations 0-4 of 40");
  CHECK(gs::master::iterations_text(40, 40, 40) == "iteration 40 of 40");
  CHECK(gs::master::iterations_text(5, 9, 0) == "iterations 5-9");
}

TEST_CASE("gBest of a round: the ElitePool's best, or the best so far when a lost swarm held a better one", "[unit][master]") {
  using gs::swarm::PoolEntry;
  const std::vector<PoolEntry> elite = {{{1.0}, -3.0}, {{2.0}, -5.0}, {{3.0}, -5.0}, {{4.0}, -1.0}};
  // the lowest value, the lowest swarm index on a tie
  CHECK(gs::swarm::choose_gbest(elite).position == std::vector<double>{2.0});
  const PoolEntry none;  // no best yet (a first report)
  CHECK(gs::swarm::choose_gbest(elite, &none).position == std::vector<double>{2.0});
  const PoolEntry worse{{9.0}, -4.0};
  CHECK(gs::swarm::choose_gbest(elite, &worse).position == std::vector<double>{2.0});
  const PoolEntry equal{{9.0}, -5.0};  // not strictly better: the round's own lBest
  CHECK(gs::swarm::choose_gbest(elite, &equal).position == std::vector<double>{2.0});
  const PoolEntry better{{9.0}, -6.0};  // the swarm that found it did not report this round
  CHECK(gs::swarm::choose_gbest(elite, &better).position == std::vector<double>{9.0});
  CHECK_THROWS_AS(gs::swarm::choose_gbest({}), std::invalid_argument);
}

TEST_CASE("gBest's measures come from the lBest at its position, none when no swap sent them", "[unit][master]") {
  gs::proto::LBest a, b;
  a.position = {0.1, 0.2};
  a.measures = {{"speed", 0.5}};
  b.position = {0.3, 0.4};  // no measures: a migrant, or an objective without them
  const std::vector<const gs::proto::LBest*> lbests{&a, nullptr, &b};
  CHECK(gs::master::measures_at(lbests, {0.1, 0.2}) == a.measures);
  CHECK(gs::master::measures_at(lbests, {0.3, 0.4}).empty());
  CHECK(gs::master::measures_at(lbests, {0.1, 0.25}).empty());
  CHECK(gs::master::speed_of(a.measures) == 0.5);
  CHECK_FALSE(gs::master::speed_of({{"falls", 1.0}}).has_value());
  CHECK(gs::master::speed_text({}).empty());
}

TEST_CASE("the history line of a walk round, with one swarm silent, key by key", "[unit][master]") {
  // round 3 of a 3-swarm walk run, reported at swap round 14; swarm 1 sent nothing
  gs::proto::LBest s0, s2;
  s0.position = {0.07, 0.2};
  s0.fitness = -8.5;  // F 8.5
  s0.wait_seconds = 1.5;
  s0.fitness_seconds = 12.0;
  s2.position = {0.08, 0.25};
  s2.fitness = -9.0;
  s2.wait_seconds = 0.5;
  s2.fitness_seconds = 11.0;
  gs::master::RoundRecord r;
  r.round = 3;
  r.iteration = 14;
  r.evaluations = 110;
  r.out_of_range = 10;
  r.failed = 1;
  r.failed_total = 2;
  r.best = {{0.08, 0.25}, -9.0};
  r.previous_best = -8.0;
  r.lbests = {&s0, nullptr, &s2};
  r.seconds = 300.0;
  r.round_seconds = 14.0;
  r.wait_seconds = 13.5;
  r.work_seconds = 0.5;
  r.rate_per_minute = gs::master::rate_per_minute(24, 14.4);  // 24 evaluations in 14.4 s: 100 a minute
  r.wall_time = 1.8e9;
  const json h = gs::master::history_line(r, gs::cluster::sense_of("walk_forward"), true);
  const json expected = {
      {"format", {{"name", "gaitswarm.history"}, {"version", 3}}},  // common/formats.hpp
      {"round", 3}, {"iteration", 14}, {"quantity", "F"}, {"sense", "maximised"},
      {"evaluations", 110}, {"out_of_range", 10}, {"positions", 120}, {"failed", 1}, {"failed_total", 2},
      {"gbest_fitness", 9.0}, {"gbest_F", 9.0}, {"gbest_position", {0.08, 0.25}}, {"gbest_speed", nullptr},
      {"gbest_change", 1.0},  // -8 - (-9): F went from 8 to 9
      {"lbest_fitness", {8.5, nullptr, 9.0}}, {"lbest_position", {{0.07, 0.2}, nullptr, {0.08, 0.25}}},
      {"swap_wait_seconds", {1.5, nullptr, 0.5}}, {"swap_fitness_seconds", {12.0, nullptr, 11.0}},
      {"swarms_reporting", {0, 2}}, {"seconds", 300.0}, {"round_seconds", 14.0}, {"master_wait_seconds", 13.5},
      {"master_work_seconds", 0.5}, {"rate_per_minute", 100.0}, {"wall_time", 1.8e9}, {"stop", nullptr}};
  CHECK(h.size() == 27);
  CHECK(h == expected);
  // with gBest's measures (the swap of swarm 2 sent them with its lBest): its speed beside F
  s2.measures = {{"speed", 0.8125}, {"falls", 0.0}};
  r.best_measures = gs::master::measures_at(r.lbests, r.best.position);
  CHECK(r.best_measures == s2.measures);
  const json m = gs::master::history_line(r, gs::cluster::sense_of("walk_forward"), true);
  CHECK(m["gbest_speed"] == 0.8125);
  CHECK(m["gbest_measures"] == json{{"falls", 0.0}, {"speed", 0.8125}});
  CHECK(gs::master::speed_text(r.best_measures) == " (0.812 m/s)");
  r.best_measures.clear();
  // a benchmark's first line: f minimised, no gbest_F, no change yet; and the last line's stop
  r.previous_best = std::numeric_limits<double>::infinity();
  r.stop = "max_iterations";
  const json b = gs::master::history_line(r, gs::cluster::sense_of("rastrigin"), false);
  CHECK(b.size() == 25);
  CHECK_FALSE(b.contains("gbest_speed"));
  CHECK_FALSE(b.contains("gbest_F"));
  CHECK(b["gbest_fitness"] == -9.0);
  CHECK(b["lbest_fitness"] == json{-8.5, nullptr, -9.0});
  CHECK(b["gbest_change"].is_null());
  CHECK(b["stop"] == "max_iterations");
  CHECK(gs::master::rate_per_minute(24, 0.0) == 0.0);
}
