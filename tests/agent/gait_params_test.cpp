#include "agent/walk/gait_params.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <nlohmann/json.hpp>

using gs::agent::walk::GaitParams;

TEST_CASE("the presets carry Table 2 and the constant-height variant", "[unit][params]") {
  const GaitParams t2 = gs::agent::walk::gait_preset("table2");
  CHECK(t2.a0 == 0.1954);
  CHECK(t2.a4 == -293.648);
  CHECK(t2.step_length == 0.141);
  CHECK(t2.swing_height == 0.083);
  CHECK(t2.step_period == 0.168);
  CHECK(t2.double_support == 0.016);
  // Eq. 1 at the step ends: 0.1954 m at both, as the walk notes work out
  CHECK(t2.height(0.168) == Approx(0.1954).margin(5e-4));
  CHECK(t2.height_rate(0.168) == Approx(-0.082).margin(1e-3));
  CHECK(t2.height_accel(0.0) == Approx(-17.58).margin(1e-2));
  const GaitParams ch = gs::agent::walk::gait_preset("constant-height");
  CHECK(ch.a1 == 0.0);
  CHECK(ch.a4 == 0.0);
  CHECK(ch.height(0.1) == ch.a0);
  CHECK(ch.step_period == t2.step_period);
  CHECK_NOTHROW(t2.validate());
  CHECK_NOTHROW(ch.validate());
  CHECK_NOTHROW(GaitParams{}.validate());
  CHECK_THROWS_WITH(gs::agent::walk::gait_preset("fast"), Catch::Contains("fast"));
}

TEST_CASE("parameters are reachable by name with their bounds", "[unit][params]") {
  const auto names = GaitParams::names();
  REQUIRE(names.size() == 34);
  CHECK(names.front() == "a0");
  CHECK(std::find(names.begin(), names.end(), "Zmp_off") != names.end());
  CHECK(std::find(names.begin(), names.end(), "D_lat") != names.end());
  // the paper's 16 come first, in Table 1's order; the posture, latency and feedback ones follow
  CHECK(names[15] == "p_xmax");
  CHECK(names[16] == "swing_ramp");
  CHECK(names.back() == "kp");
  GaitParams p;
  p.set("Ts", 0.3);
  CHECK(p.step_period == 0.3);
  CHECK(p.get("Ts") == 0.3);
  p.set("x_f", 0.012);
  CHECK(p.com_offset == 0.012);
  CHECK(GaitParams::bounds("D_lat").max == Approx(0.04));
  CHECK(GaitParams::bounds("S_theta").max == Approx(15.0 * std::numbers::pi / 180.0));
  CHECK(GaitParams::info("Hsw").unit == "m");
  // every default lies inside its bounds
  for (const auto& info : GaitParams::info()) {
    INFO(info.name);
    CHECK(info.default_value >= info.bounds.min);
    CHECK(info.default_value <= info.bounds.max);
    CHECK(GaitParams{}.get(info.name) == info.default_value);
  }
  CHECK_THROWS_WITH(p.get("Tz"), Catch::Contains("Tz"));
  CHECK_THROWS_WITH(p.set("Tz", 1.0), Catch::Contains("Tz"));
}

TEST_CASE("bad gait parameters are rejected naming the parameter, value and range", "[unit][params]") {
  GaitParams p;
  p.step_period = -0.1;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("Ts") && Catch::Contains("-0.1") && Catch::Contains("[0.08, 0.6]"));
  p = GaitParams{};
  p.double_support = 0.25;
  p.step_period = 0.2;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("Td") && Catch::Contains("shorter than Ts"));
  p = GaitParams{};
  p.swing_height = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("Hsw") && Catch::Contains("nan"));
  p = GaitParams{};
  p.a2 = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("a2"));
}

TEST_CASE("JSON round trip and layered JSON input", "[unit][params]") {
  GaitParams p = gs::agent::walk::gait_preset("table2");
  p.zmp_offset = 0.0123456789;
  p.com_offset = -0.004;
  const nlohmann::json j = gs::agent::walk::to_json(p);
  CHECK(j.size() == 34);
  const GaitParams q = gs::agent::walk::gait_from_json(nlohmann::json::parse(j.dump()));
  for (const auto& name : GaitParams::names()) {
    INFO(name);
    CHECK(q.get(name) == p.get(name));
  }
  // only what differs
  const GaitParams r = gs::agent::walk::gait_from_json(nlohmann::json{{"Ts", 0.25}});
  CHECK(r.step_period == 0.25);
  CHECK(r.a0 == GaitParams{}.a0);
  CHECK_THROWS_WITH(gs::agent::walk::gait_from_json(nlohmann::json{{"Tss", 0.25}}), Catch::Contains("Tss"));
  CHECK_THROWS_WITH(gs::agent::walk::gait_from_json(nlohmann::json{{"Ts", "fast"}}), Catch::Contains("Ts"));
  CHECK_THROWS_WITH(gs::agent::walk::gait_from_json(nlohmann::json{{"Ts", 5.0}}), Catch::Contains("Ts = 5"));
  CHECK_THROWS(gs::agent::walk::gait_from_json(nlohmann::json::array()));
}
