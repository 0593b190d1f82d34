#include "common/swarm/params.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace sw = gs::swarm;

namespace {

sw::Params valid() {
  sw::Params p;
  p.lower.assign(3, -1.0);
  p.upper.assign(3, 2.0);
  p.max_evaluations = 1000;
  return p;
}

}  // namespace

TEST_CASE("valid parameters pass", "[unit][params]") {
  CHECK_NOTHROW(sw::validate(valid()));
  sw::Params p = valid();
  p.init_lower.assign(3, -0.5);
  p.init_upper.assign(3, 0.5);
  p.names = {"a", "b", "c"};
  p.max_evaluations = 0;
  p.max_iterations = 5;
  CHECK_NOTHROW(sw::validate(p));
}

TEST_CASE("a bad parameter is rejected with its name, the value and the allowed range",
          "[unit][params]") {
  struct Case {
    const char* what;
    std::function<void(sw::Params&)> spoil;
    const char* message;
  };
  const auto c = GENERATE(
      Case{"swarms", [](sw::Params& p) { p.swarms = 0; }, "swarms = 0 is out of range (allowed: 1 to 10000)"},
      Case{"particles", [](sw::Params& p) { p.particles = 1; }, "particles = 1 is out of range (allowed: 2 to 100000)"},
      Case{"P", [](sw::Params& p) { p.migration_period = 0; }, "migration_period = 0 is out of range (allowed: 1 to"},
      Case{"m", [](sw::Params& p) { p.refresh_gap = -3; }, "refresh_gap = -3 is out of range (allowed: 1 to"},
      Case{"w0", [](sw::Params& p) { p.w0 = 1.5; }, "w0 = 1.5 is out of range (allowed: 0 to 1)"},
      Case{"w1", [](sw::Params& p) { p.w1 = -0.1; }, "w1 = -0.1 is out of range (allowed: 0 to 1)"},
      Case{"c1", [](sw::Params& p) { p.c1 = -1.0; }, "c1 = -1 is out of range (allowed: 0 to 4)"},
      Case{"c2", [](sw::Params& p) { p.c2 = std::nan(""); }, "c2 = nan is out of range (allowed: 0 to 4)"},
      Case{"vmax", [](sw::Params& p) { p.vmax_fraction = 0.0; },
           "vmax_fraction = 0 is out of range (allowed: greater than 0 and at most 1)"},
      Case{"no bounds", [](sw::Params& p) { p.lower.clear(); }, "lower.size() = 0 is out of range"},
      Case{"upper size", [](sw::Params& p) { p.upper.pop_back(); }, "upper.size() = 2 is out of range (allowed: 3"},
      Case{"upper below lower", [](sw::Params& p) { p.upper[1] = -2.0; },
           "upper[1] = -2 is out of range (allowed: a finite number above lower[1] = -1)"},
      Case{"infinite lower", [](sw::Params& p) { p.lower[2] = -std::numeric_limits<double>::infinity(); },
           "lower[2] = -inf is out of range (allowed: a finite number)"},
      Case{"init outside", [](sw::Params& p) { p.init_lower.assign(3, -5.0); p.init_upper.assign(3, 0.0); },
           "init_lower[0] = -5 is out of range (allowed: inside the search range -1 to 2)"},
      Case{"init one sided", [](sw::Params& p) { p.init_lower.assign(3, 0.0); },
           "init_upper.size() = 0 is out of range"},
      Case{"start size", [](sw::Params& p) { p.start_position = {0.0}; },
           "start_position.size() = 1 is out of range (allowed: 0 or 3"},
      Case{"start outside", [](sw::Params& p) { p.start_position = {0.0, 2.5, 0.0}; },
           "start_position[1] = 2.5 is out of range (allowed: inside the search range"},
      Case{"names", [](sw::Params& p) { p.names = {"x"}; }, "names.size() = 1 is out of range (allowed: 0 or 3"},
      Case{"no stop", [](sw::Params& p) { p.max_evaluations = 0; },
           "max_iterations and max_evaluations = 0 is out of range (allowed: at least one of them positive)"},
      Case{"negative iterations", [](sw::Params& p) { p.max_iterations = -1; }, "max_iterations = -1 is out of range"},
      Case{"target", [](sw::Params& p) { p.target_fitness = std::nan(""); }, "target_fitness = nan"});
  INFO(c.what);
  sw::Params p = valid();
  c.spoil(p);
  CHECK_THROWS_AS(sw::validate(p), std::invalid_argument);
  CHECK_THROWS_WITH(sw::validate(p), Catch::StartsWith("swarm params: ") && Catch::Contains(c.message));
}

TEST_CASE("the variants set the paper-text or the released-code settings", "[unit][params]") {
  const sw::Params paper = sw::with_variant(valid(), sw::Variant::paper);
  CHECK(paper.pc_formula == sw::PcFormula::paper);
  CHECK(paper.refresh_gap == 7);
  CHECK(paper.reset_on_improvement);
  CHECK(paper.w1 == 0.4);
  const sw::Params code = sw::with_variant(valid(), sw::Variant::code);
  CHECK(code.pc_formula == sw::PcFormula::code);
  CHECK(code.refresh_gap == 5);
  CHECK_FALSE(code.reset_on_improvement);
  CHECK(code.w1 == 0.2);
  CHECK(sw::default_params(sw::Algorithm::clpso).c2 == 0.0);
  CHECK(sw::default_params(sw::Algorithm::pso).c2 == 1.49445);
  CHECK(sw::parse_variant("code") == sw::Variant::code);
  CHECK(sw::parse_algorithm("pso") == sw::Algorithm::pso);
  CHECK_THROWS_WITH(sw::parse_algorithm("de"), Catch::Contains("'de'"));
  CHECK_THROWS_WITH(sw::parse_variant("book"), Catch::Contains("'book'"));
}

TEST_CASE("the defaults are the released code's variant, which reproduces Table IV", "[unit][params]") {
  // the variant whose 30-D Rastrigin reaches the published 4.85e-10 (clpso_tables_test)
  const sw::Params d = valid();
  const sw::Params code = sw::with_variant(d, sw::Variant::code);
  CHECK(d.pc_formula == sw::PcFormula::code);
  CHECK(d.refresh_gap == code.refresh_gap);
  CHECK(d.reset_on_improvement == code.reset_on_improvement);
  CHECK(d.w1 == code.w1);
  CHECK(d.tournament_excludes_self == code.tournament_excludes_self);
  CHECK(sw::default_params(sw::Algorithm::clpso).w1 == 0.2);
  // PSO keeps PSO-w's 0.9 -> 0.4 of the CLPSO paper's tables
  CHECK(sw::default_params(sw::Algorithm::pso).w1 == 0.4);
}

TEST_CASE("the learning probability follows Eq. (10) or the released code", "[unit][params]") {
  // values worked out independently: 0.05 + 0.45 (e^(10 (i-1)/39) - 1) / (e^10 - 1), ps = 40
  using sw::PcFormula;
  CHECK(sw::learning_probability(PcFormula::paper, 0, 40) == Approx(0.05).epsilon(1e-14));
  CHECK(sw::learning_probability(PcFormula::paper, 1, 40) == Approx(0.05000597159920022).epsilon(1e-13));
  CHECK(sw::learning_probability(PcFormula::paper, 19, 40) == Approx(0.052646925466574686).epsilon(1e-13));
  CHECK(sw::learning_probability(PcFormula::paper, 39, 40) == Approx(0.5).epsilon(1e-14));
  CHECK(sw::learning_probability(PcFormula::paper, 4, 10) == Approx(0.05171931215102055).epsilon(1e-13));
  // 0.5 (e^(5 (i-1)/39) - 1) / (e^5 - 1)
  CHECK(sw::learning_probability(PcFormula::code, 0, 40) == 0.0);
  CHECK(sw::learning_probability(PcFormula::code, 1, 40) == Approx(0.000463955071991538).epsilon(1e-12));
  CHECK(sw::learning_probability(PcFormula::code, 19, 40) == Approx(0.03536342461156888).epsilon(1e-13));
  CHECK(sw::learning_probability(PcFormula::code, 39, 40) == Approx(0.5).epsilon(1e-14));
  CHECK(sw::learning_probability(PcFormula::code, 4, 10) == Approx(0.02790732659902583).epsilon(1e-13));
  CHECK_THROWS(sw::learning_probability(PcFormula::paper, 40, 40));
}

TEST_CASE("the inertia falls linearly from w0 to w1 over max_evaluations / (n k) moves",
          "[unit][params]") {
  sw::Params p = valid();
  p.max_evaluations = 200000;
  p.particles = 40;
  CHECK(sw::inertia_horizon(p) == 5000);
  // the default w 0.9 -> 0.2 (code variant)
  CHECK(sw::inertia(p, 0) == Approx(0.9));
  CHECK(sw::inertia(p, 2500) == Approx(0.55));
  CHECK(sw::inertia(p, 5000) == Approx(0.2));
  CHECK(sw::inertia(p, 6000) == Approx(0.2));
  p.swarms = 4;
  CHECK(sw::inertia_horizon(p) == 1250);
  p.max_iterations = 100;
  CHECK(sw::inertia_horizon(p) == 100);
  CHECK(sw::inertia(p, 25) == Approx(0.725));
}
