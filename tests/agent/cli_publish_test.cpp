// The trial's side channel for a watcher (agent/cli_publish.hpp): the plan moved onto the field,
// the tick lines, and the pacing.
#include "agent/cli_publish.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

using namespace gs::agent;
using nlohmann::json;

TEST_CASE("the plan line puts the walk's landings on the field", "[unit]") {
  // one left step to (0.1, 0.05) in the walk's frame, landing 1.2 s into the walk; the walk starts
  // at (-10, 0) facing +y (pi/2): on the field, by hand, (-10 - 0.05, 0 + 0.1), yaw pi/2
  walk::FootstepPlan plan;
  walk::Footstep st;
  st.swing = walk::Side::left;
  st.to = {0.1, 0.05, 0.0};
  st.land = 1.2;
  plan.steps.push_back(st);
  st.swing = walk::Side::right;
  st.to = {0.2, -0.05, 0.1};
  st.land = 1.5;
  plan.steps.push_back(st);
  const json j = json::parse(plan_line(3, plan, {-10.0, 0.0}, M_PI / 2, 4.0));
  CHECK(j["type"] == "plan");
  CHECK(j["trial"] == 3);
  CHECK(j["sim_time"] == 4.0);
  REQUIRE(j["steps"].size() == 2);
  CHECK(j["steps"][0]["foot"] == "left");
  CHECK_THAT(j["steps"][0]["x"].get<double>(), Catch::Matchers::WithinAbs(-10.05, 1e-12));
  CHECK_THAT(j["steps"][0]["y"].get<double>(), Catch::Matchers::WithinAbs(0.1, 1e-12));
  CHECK_THAT(j["steps"][0]["yaw"].get<double>(), Catch::Matchers::WithinAbs(M_PI / 2, 1e-12));
  CHECK_THAT(j["steps"][0]["land"].get<double>(), Catch::Matchers::WithinAbs(5.2, 1e-12));
  CHECK(j["steps"][1]["foot"] == "right");
  CHECK_THAT(j["steps"][1]["x"].get<double>(), Catch::Matchers::WithinAbs(-9.95, 1e-12));
  CHECK_THAT(j["steps"][1]["y"].get<double>(), Catch::Matchers::WithinAbs(0.2, 1e-12));
  CHECK_THAT(j["steps"][1]["yaw"].get<double>(), Catch::Matchers::WithinAbs(M_PI / 2 + 0.1, 1e-12));
}

TEST_CASE("the publisher writes whole lines, a tick every 5 cycles, and paces the walk", "[unit]") {
  const std::string path = (std::filesystem::temp_directory_path() / ("gs-publish-" + std::to_string(::getpid()))).string();
  std::filesystem::remove(path);
  {
    // 50 cycles of 20 ms (1 s of walk) at 10 x real time: at least 0.1 s of the wall
    Publisher p(path, 10.0);
    p.begin_trial(1);
    const auto t0 = std::chrono::steady_clock::now();
    for (int c = 0; c < 50; ++c) p.cycle(7.0 + 0.02 * c, 0.02 * c, c / 10);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(wall >= 0.098 - 1e-3);
  }
  std::ifstream in(path);
  std::vector<json> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(json::parse(l));
  REQUIRE(lines.size() == 10);
  CHECK(lines[0] == json({{"type", "tick"}, {"trial", 1}, {"sim_time", 7.0}, {"walk_time", 0.0}, {"step", 0}}));
  CHECK_THAT(lines[9]["sim_time"].get<double>(), Catch::Matchers::WithinAbs(7.9, 1e-12));
  CHECK(lines[9]["step"] == 4);
  std::filesystem::remove(path);
  CHECK_THROWS_WITH(Publisher(path, -1.0), Catch::Contains("--pace"));
  CHECK_THROWS_WITH(Publisher("/nonexistent/dir/x.jsonl", 0.0), Catch::Contains("--publish: cannot write"));
}
