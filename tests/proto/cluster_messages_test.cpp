#include "proto/cluster_messages.hpp"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "proto/framing.hpp"

using namespace gs::proto;

namespace {

Params sample_params() {
  Params p;
  p.swarm.swarms = 4;
  p.swarm.particles = 10;
  p.swarm.migration_period = 5;
  p.swarm.refresh_gap = 7;
  p.swarm.w0 = 0.9;
  p.swarm.w1 = 0.4;
  p.swarm.c1 = 1.49445;
  p.swarm.c2 = 1.2;
  p.swarm.names = {"step_length", "step_height", "period"};
  p.swarm.lower = {0.0, 0.01, 0.2};
  p.swarm.upper = {0.1, 0.05, 1.0};
  p.swarm.seed = 18446744073709551615ull;  // the largest seed survives JSON
  p.swarm.max_iterations = 200;
  p.swarm.target_fitness = -1.25;
  p.objective = "walk_forward";
  p.swarm.algorithm = gs::swarm::Algorithm::pso;
  p.swarm.pc_formula = gs::swarm::PcFormula::code;
  p.swarm.reset_on_improvement = false;
  p.swarm.tournament_excludes_self = false;
  p.swarm.adopt_migrant = false;
  p.swarm.vmax_fraction = 0.15;
  p.swarm.boundary = gs::swarm::Boundary::clamp;
  p.swarm.init_lower = {0.0, 0.01, 0.3};
  p.swarm.init_upper = {0.05, 0.02, 0.5};
  p.swarm.start_position = {0.04, 0.015, 0.4};
  p.swarm.max_evaluations = 123456789012LL;
  p.objective_config = R"({"gait":{"Ds":0.07},"trial":{"duration":10}})";
  return p;
}

// a CMA-ES run: its settings pass through in algorithm_config
Params generational_params() {
  Params p = sample_params();
  p.swarm.algorithm = gs::swarm::Algorithm::cmaes;
  p.swarm.algorithm_config = R"({"force_bounds":false,"sigma0":0.3})";
  return p;
}

ClusterMessage msg(ClusterBody body) { return ClusterMessage{kClusterProtocolVersion, "tok", std::move(body)}; }

}  // namespace

TEST_CASE("every message kind survives to_json then parse", "[unit][cluster]") {
  const std::vector<ClusterMessage> all = {
      msg(Hello{Role::swap, 2, 0}),
      msg(Hello{Role::client, 1, 7}),
      msg(sample_params()),
      msg(PBest{7, 12, {0.05, 0.02, 0.5}, -3.5}),
      msg(LocalPool{12, {{{0.05, 0.02, 0.5}, -3.5}, {{0.01, 0.03, 0.7}, 1e-300}}}),
      msg(LBest{2, 3, {0.05, 0.02, 0.5}, -3.5}),
      msg(GBest{3, {0.05, 0.02, 0.5}, -4.0}),
      msg(Stop{"max iterations reached"}),
      msg(Heartbeat{}),
      msg(ErrorMessage{"objective \"x\" unknown"}),
      msg(PBest{3, 0, {0.05, 0.02, 0.5}, std::numeric_limits<double>::infinity(), false, 0.0}),
      msg(PBest{3, 4, {0.05, 0.02, 0.5}, -1.0, true, 0.75}),
      msg(LBest{1, 9, {0.05, 0.02, 0.5}, -3.5, 400, 1.5, 1.25}),
      msg(LBest{1, 9, {0.05, 0.02, 0.5}, -3.5, 297, 1.5, 1.25, 23}),
      msg(LocalPool{1, {{{0.05, 0.02, 0.5}, std::numeric_limits<double>::infinity()}, {{0.01, 0.03, 0.7}, 2.0}}}),
      msg(Welcome{1, 2, 0, sample_params(), std::nullopt, {}}),
      msg(Welcome{1, 2, 7, sample_params(), PoolEntry{{0.05, 0.02, 0.5}, -2.0},
                  std::vector<PoolEntry>(10, PoolEntry{{0.01, 0.03, 0.7}, 1.0})}),
      msg(Hello{Role::client, 1, -1}),
      msg(Welcome{1, 2, 7, sample_params(), std::nullopt, {}, true}),
      msg(PBest{3, 6, {0.05, 0.02, 0.5}, -1.0, false, 0.0, true}),
      msg(PBest{3, 7, {0.05, 0.02, 0.5}, -1.0, true, 1.5, false, "timeout"}),
      msg(LBest{1, 9, {0.05, 0.02, 0.5}, -3.5, 297, 1.5, 1.25, 23, 4}),
      msg(Resume{10, 297, 23, 4}),
      msg(Resume{0, 0, 0}),
      msg(Resume{15, 118, 10}),
      msg(Resume{15, 118, 10, 0, "{\"format\":1}", PoolEntry{{0.05, 0.02, 0.5}, -4.0}}),
      msg(LBest{1, 9, {0.05, 0.02, 0.5}, -3.5, 297, 1.5, 1.25, 23, 0, "{\"format\":1,\"archive\":\"22 serialization::archive\"}"}),
      msg(Evaluate{4, 3, {0.05, 0.02, 0.5}}),
      msg(Fitness{2, 4, 3, -1.5, 0.25}),
      msg(Fitness{2, 4, 3, std::numeric_limits<double>::infinity(), 0.0}),
      msg(generational_params()),
      msg(Welcome{1, 2, 7, generational_params(), std::nullopt, {}}),
      // a walk's measures ride with the pbest, the lbest and a generational fitness
      msg(PBest{3, 7, {0.05, 0.02, 0.5}, -1.0, true, 1.5, false, "", {{"speed", 0.8125}, {"falls", 0.0}}}),
      msg(LBest{1, 9, {0.05, 0.02, 0.5}, -3.5, 297, 1.5, 1.25, 23, 0, "", {{"speed", 0.1 + 0.2}}}),
      msg(Fitness{2, 4, 3, -1.5, 0.25, "", {{"speed", 0.75}, {"falls", 2.0}}}),
  };
  for (const auto& m : all) {
    const std::string text = to_json(m);
    CAPTURE(text);
    auto back = parse_cluster_message(text, 3);
    REQUIRE(back.ok());
    CHECK(back.value() == m);
    CHECK_THAT(text, Catch::Contains("\"type\":\"" + std::string(cluster_type(m.body)) + "\"") &&
                         Catch::Contains("\"token\":\"tok\"") && Catch::Contains("\"version\":2"));
  }
}

TEST_CASE("boundary: left off the wire when it is CLPSO's skip, and a params message without it skips", "[unit][cluster]") {
  Params p = sample_params();
  CHECK_THAT(to_json(msg(p)), Catch::Contains("\"boundary\":\"clamp\""));
  p.swarm.boundary = gs::swarm::Boundary::skip;
  const std::string text = to_json(msg(p));
  CHECK_THAT(text, !Catch::Contains("boundary"));
  auto back = parse_cluster_message(text, 3);
  REQUIRE(back.ok());
  CHECK(std::get<Params>(back.value().body).swarm.boundary == gs::swarm::Boundary::skip);
  std::string bad = to_json(msg(sample_params()));
  bad.replace(bad.find("\"clamp\""), 7, "\"wall\"");
  auto refused = parse_cluster_message(bad, 3);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().field == "params.boundary");
  CHECK_THAT(refused.error().reason, Catch::Contains("boundary 'wall' is not one of skip, clamp"));
}

TEST_CASE("random positions and fitnesses round-trip exactly through framed JSON", "[property][cluster]") {
  const auto seed = GENERATE(range<std::uint64_t>(1, 31));
  CAPTURE(seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(-1e6, 1e6);
  std::uniform_int_distribution<std::size_t> dim(1, 40);
  PBest b{static_cast<int>(seed), static_cast<int>(seed * 3), {}, x(rng)};
  b.position.resize(dim(rng));
  for (auto& v : b.position) v = x(rng);
  const ClusterMessage m = msg(b);
  FrameDecoder d;
  const std::string frame = encode_frame(to_json(m));
  auto r = d.feed(frame);
  REQUIRE(r.status == FrameStatus::complete);
  auto back = parse_cluster_message(r.payload, b.position.size());
  REQUIRE(back.ok());
  CHECK(back.value() == m);
}

TEST_CASE("the example in the header parses", "[unit][cluster]") {
  auto m = parse_cluster_message(
      R"({"type":"pbest","version":2,"token":"s3cret","client":4,"iteration":12,"position":[0.1,0.2],"fitness":-3.5})");
  REQUIRE(m.ok());
  CHECK(m.value().token == "s3cret");
  CHECK(std::get<PBest>(m.value().body) == PBest{4, 12, {0.1, 0.2}, -3.5});
}

TEST_CASE("bad messages name the field and the value", "[unit][cluster]") {
  struct Case {
    const char* json;
    const char* field;
    const char* says;
  };
  const Case cases[] = {
      {R"({"type":"pbest","version":2,"token":"t","client":4,"iteration":12,"position":[0.1],"fitness":true})",
       "pbest.fitness", "got true"},
      {R"({"type":"pbest","version":2,"token":"t","client":4,"iteration":1,"position":[0.1],"fitness":1,"evaluated":1})",
       "pbest.evaluated", "expected true or false"},
      {R"({"type":"welcome","version":2,"token":"t","swarm":0,"client":0,"iteration":3,"params":5})", "params",
       "expected an object"},
      {R"({"type":"pbest","version":2,"token":"t","client":"4","iteration":12,"position":[0.1],"fitness":1})",
       "pbest.client", "got \"4\""},
      {R"({"type":"pbest","version":2,"token":"t","client":4,"position":[0.1],"fitness":1})", "pbest.iteration",
       "missing"},
      {R"({"type":"pbest","version":2,"token":"t","client":4,"iteration":1.5,"position":[0.1],"fitness":1})",
       "pbest.iteration", "got 1.5"},
      {R"({"type":"pbest","version":2,"token":"t","client":4,"iteration":1,"position":[0.1,"a"],"fitness":1})",
       "pbest.position[1]", "got \"a\""},
      {R"({"type":"pbest","version":2,"token":"t","client":4,"iteration":1,"position":[],"fitness":1})",
       "pbest.position", "empty"},
      {R"({"type":"gbest","version":2,"token":"t","round":1,"position":[0.1,0.2],"fitness":1})", "gbest.position",
       "has 2 coordinates, expected 3"},
      {R"({"type":"local_pool","version":2,"token":"t","iteration":1,"entries":[{"position":[1,2,3],"fitness":1},{"position":[1,2],"fitness":1}]})",
       "local_pool.entries[1].position", "has 2 coordinates"},
      {R"({"type":"lbest","version":2,"token":"t","swarm":1,"round":1,"position":[1,2,3],"fitness":"NaN"})",
       "lbest.fitness", "got \"NaN\""},
      {R"({"type":"lbest","version":2,"token":"t","swarm":1,"round":1,"position":[1,2,3],"fitness":1,"out_of_range":-2})",
       "lbest.out_of_range", "got -2"},
      {R"({"type":"hello","version":2,"token":"t","role":"boss","swarm":1,"client":0})", "hello.role", "\"boss\""},
      {R"({"type":"evaluate","version":2,"token":"t","iteration":1,"index":-1,"position":[1,2,3]})", "evaluate.index",
       "got -1"},
      {R"({"type":"evaluate","version":2,"token":"t","iteration":1,"index":0,"position":[1,2]})", "evaluate.position",
       "has 2 coordinates, expected 3"},
      {R"({"type":"fitness","version":2,"token":"t","client":0,"iteration":1,"index":0,"fitness":"x"})",
       "fitness.fitness", "got \"x\""},
      {R"({"type":"fitness","version":2,"token":"t","client":0,"iteration":1,"fitness":1})", "fitness.index", "missing"},
      {R"({"type":"resume","version":2,"token":"t","iteration":1,"evaluations":0,"out_of_range":0,"state":5})",
       "resume.state", "expected a string"},
      {R"({"type":"pbest","version":2,"token":"t","client":4,"iteration":1,"position":[1,2,3],"fitness":1,"measures":{"speed":"fast"}})",
       "pbest.measures.speed", "expected a number"},
      {R"({"type":"lbest","version":2,"token":"t","swarm":1,"round":1,"position":[1,2,3],"fitness":1,"measures":[0.8]})",
       "lbest.measures", "expected an object of numbers"},
      {R"({"type":"fitness","version":2,"token":"t","client":0,"iteration":1,"index":0,"fitness":1,"measures":{"":1}})",
       "fitness.measures", "a name of 1 to 32 characters"},
      {R"({"type":"dance","version":2,"token":"t"})", "type", "unknown message type \"dance\""},
      {R"({"version":2,"token":"t"})", ".type", "missing"},
      {R"({"type":"stop","version":1,"token":"t","reason":"x"})", "version", "expected 2, got 1"},
      {R"({"type":"stop","version":2,"token":"","reason":"x"})", "token", "empty"},
      {R"({"type":"stop","version":2,"reason":"x"})", ".token", "missing"},
      {R"([1,2])", "", "expected a JSON object"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.json);
    auto r = parse_cluster_message(c.json, 3);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().field == c.field);
    CHECK_THAT(r.error().reason, Catch::Contains(c.says));
  }
  auto syntax = parse_cluster_message(R"({"type": "stop", )");
  REQUIRE_FALSE(syntax.ok());
  CHECK_THAT(syntax.error().reason, Catch::Contains("not valid JSON"));
  CHECK(syntax.error().offset == 18);
}

TEST_CASE("params are validated field by field", "[unit][cluster]") {
  struct Case {
    const char* field;
    const char* says;
    void (*spoil)(Params&);
  };
  const Case cases[] = {
      // the swarm's settings: the swarm core's validator, its message naming the setting
      {"params", "swarms = 0 is out of range", [](Params& p) { p.swarm.swarms = 0; }},
      {"params", "particles = 1 is out of range (allowed: 2 to", [](Params& p) { p.swarm.particles = 1; }},
      {"params", "migration_period = 0", [](Params& p) { p.swarm.migration_period = 0; }},
      {"params", "refresh_gap = 0", [](Params& p) { p.swarm.refresh_gap = 0; }},
      {"params", "c1 = -1", [](Params& p) { p.swarm.c1 = -1.0; }},
      {"params", "w0 = nan", [](Params& p) { p.swarm.w0 = std::nan(""); }},
      {"params", "upper.size() = 3", [](Params& p) { p.swarm.lower.pop_back(); }},
      {"params", "upper[1] = 0.01 is out of range (allowed: a finite number above lower[1]",
       [](Params& p) { p.swarm.upper[1] = p.swarm.lower[1]; }},
      {"params", "upper[2] = inf", [](Params& p) { p.swarm.upper[2] = std::numeric_limits<double>::infinity(); }},
      {"params", "lower.size() = 0", [](Params& p) {
         p.swarm.names.clear();
         p.swarm.lower.clear();
         p.swarm.upper.clear();
       }},
      {"params", "max_iterations = -1", [](Params& p) { p.swarm.max_iterations = -1; }},
      {"params", "vmax_fraction = 0 ", [](Params& p) { p.swarm.vmax_fraction = 0.0; }},
      {"params", "init_lower.size() = 1", [](Params& p) { p.swarm.init_lower = {0.0}; }},
      {"params", "init_upper[0] = 0.5 is out of range (allowed: inside the search range", [](Params& p) {
         p.swarm.init_lower = {0.0, 0.01, 0.2};
         p.swarm.init_upper = {0.5, 0.05, 1.0};
       }},
      {"params", "start_position[2] = 9 is out of range", [](Params& p) { p.swarm.start_position[2] = 9.0; }},
      {"params", "names.size() = 2", [](Params& p) { p.swarm.names.pop_back(); }},
      // what the wire adds
      {"params.dimensions", "has 0 names for 3 dimensions", [](Params& p) { p.swarm.names.clear(); }},
      {"params.dimensions[1]", "is empty", [](Params& p) { p.swarm.names[1].clear(); }},
      {"params.algorithm_config", "JSON object", [](Params& p) { p.swarm.algorithm_config = "7"; }},
      {"params.objective_config", "JSON object", [](Params& p) { p.objective_config = "[1]"; }},
      {"params.stop.wall_seconds", "> 0", [](Params& p) { p.wall_seconds = -5.0; }},
      {"params.objective", "empty", [](Params& p) { p.objective.clear(); }},
  };
  CHECK_FALSE(validate(msg(sample_params())).has_value());
  for (const auto& c : cases) {
    CAPTURE(c.field);
    Params p = sample_params();
    c.spoil(p);
    auto e = validate(msg(p));
    REQUIRE(e);
    CHECK(e->field == c.field);
    CHECK_THAT(e->reason, Catch::Contains(c.says));
    // the writer refuses what a reader would refuse
    CHECK_THROWS_WITH(to_json(msg(p)), Catch::Contains(c.field));
  }
  // the names the wire spells out: an unknown algorithm or Pc formula is refused by the reader
  const std::string text = to_json(msg(sample_params()));
  const std::array<std::array<std::string, 4>, 2> renamed = {{
      {R"("algorithm":"pso")", R"("algorithm":"cma")", "params.algorithm", "algorithm 'cma' is not one of clpso"},
      {R"("pc_formula":"code")", R"("pc_formula":"x")", "params.pc_formula", "expected paper or code, got \"x\""},
  }};
  for (const auto& [from, to, field, says] : renamed) {
    std::string spoilt = text;
    REQUIRE(spoilt.find(from) != std::string::npos);
    spoilt.replace(spoilt.find(from), from.size(), to);
    auto r = parse_cluster_message(spoilt);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().field == field);
    CHECK_THAT(r.error().reason, Catch::Contains(says));
  }
}

TEST_CASE("measures: at most 16 names, finite values, and a message without them reads as before", "[unit][cluster]") {
  PBest many{1, 2, {0.05, 0.02, 0.5}, -1.0};
  for (int i = 0; i < 17; ++i) many.measures[std::string(1, static_cast<char>('a' + i))] = i;
  CHECK_THROWS_WITH(to_json(msg(many)), Catch::Contains("pbest.measures") && Catch::Contains("more than 16"));
  PBest nan{1, 2, {0.05, 0.02, 0.5}, -1.0};
  nan.measures["speed"] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(to_json(msg(nan)), Catch::Contains("pbest.measures.speed"));
  // an older peer's pbest (no measures key) parses with none
  auto old = parse_cluster_message(
      R"({"type":"pbest","version":2,"token":"t","client":4,"iteration":1,"position":[1,2,3],"fitness":1})", 3);
  REQUIRE(old.ok());
  CHECK(std::get<PBest>(old.value().body).measures.empty());
  CHECK_THAT(to_json(msg(PBest{1, 2, {0.05, 0.02, 0.5}, -1.0})), !Catch::Contains("measures"));
}

TEST_CASE("a NaN fitness cannot be sent", "[unit][cluster]") {
  const ClusterMessage m = msg(PBest{1, 1, {0.0}, std::nan("")});
  auto e = validate(m);
  REQUIRE(e);
  CHECK(e->field == "pbest.fitness");
  CHECK_THAT(e->reason, Catch::Contains("NaN"));
  CHECK_THROWS_AS(to_json(m), std::invalid_argument);
}

TEST_CASE("+inf goes on the wire as null and reads back as +inf", "[unit][cluster]") {
  const std::string text = to_json(msg(PBest{3, 0, {0.5}, std::numeric_limits<double>::infinity(), false, 0.0}));
  CHECK_THAT(text, Catch::Contains("\"fitness\":null") && Catch::Contains("\"evaluated\":false"));
  auto back = parse_cluster_message(text);
  REQUIRE(back.ok());
  CHECK(std::isinf(std::get<PBest>(back.value().body).fitness));
  // -inf is refused by the writer
  CHECK_THROWS_AS(to_json(msg(PBest{3, 0, {0.5}, -std::numeric_limits<double>::infinity(), true, 0.0})),
                  std::invalid_argument);
}

TEST_CASE("a rejoin welcome needs the held pbest and the whole pool", "[unit][cluster]") {
  auto e = validate(msg(Welcome{1, 2, 7, sample_params(), std::nullopt, {}}));
  REQUIRE(e);
  CHECK(e->field == "welcome.pool");
  auto range = validate(msg(Welcome{1, 10, 0, sample_params(), std::nullopt, {}}));
  REQUIRE(range);
  CHECK(range->field == "welcome.client");
}

TEST_CASE("a resync welcome (a restarted swap) carries no pbest or pool, resume and held are checked", "[unit][cluster]") {
  CHECK_FALSE(validate(msg(Welcome{1, 2, 7, sample_params(), std::nullopt, {}, true})));
  auto at_zero = validate(msg(Welcome{1, 2, 0, sample_params(), std::nullopt, {}, true}));
  REQUIRE(at_zero);
  CHECK(at_zero->field == "welcome.resync");
  auto with_pbest = validate(msg(Welcome{1, 2, 7, sample_params(), PoolEntry{{0.05, 0.02, 0.5}, -2.0},
                                         std::vector<PoolEntry>(10, PoolEntry{{0.01, 0.03, 0.7}, 1.0}), true}));
  REQUIRE(with_pbest);
  CHECK(with_pbest->field == "welcome.resync");
  auto negative = validate(msg(Resume{-1, 0, 0}));
  REQUIRE(negative);
  CHECK(negative->field == "resume.iteration");
  auto counts = parse_cluster_message(R"({"type":"resume","version":2,"token":"tok","iteration":5,"evaluations":-3,"out_of_range":0})");
  REQUIRE_FALSE(counts.ok());
  CHECK(counts.error().field == "resume.evaluations");
  // "held" is optional: an older client's pbest reads as a new evaluation
  auto plain = parse_cluster_message(
      R"({"type":"pbest","version":2,"token":"tok","client":1,"iteration":3,"position":[0.1],"fitness":2.0})");
  REQUIRE(plain.ok());
  CHECK_FALSE(std::get<PBest>(plain.value().body).held);
  CHECK(cluster_type(msg(Resume{}).body) == "resume");
}

TEST_CASE("a generational algorithm's welcome carries no pbest, pool or resync", "[unit][cluster]") {
  const Params p = generational_params();
  CHECK_FALSE(validate(msg(Welcome{1, 2, 7, p, std::nullopt, {}})));
  auto resync = validate(msg(Welcome{1, 2, 7, p, std::nullopt, {}, true}));
  REQUIRE(resync);
  CHECK(resync->field == "welcome.pool");
  auto pool = validate(msg(Welcome{1, 2, 7, p, PoolEntry{{0.05, 0.02, 0.5}, -2.0},
                                   std::vector<PoolEntry>(10, PoolEntry{{0.01, 0.03, 0.7}, 1.0})}));
  REQUIRE(pool);
  CHECK(pool->field == "welcome.pool");
  // algorithm_config is left out for CLPSO and PSO, and an older message without it reads as "{}"
  CHECK_THAT(to_json(msg(sample_params())), !Catch::Contains("algorithm_config"));
}
