#include "agent/runtime/robot_state.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <vector>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

namespace {
constexpr double deg = 180.0 / std::numbers::pi;
}

TEST_CASE("the torso's heading is myorien less the head yaw (rcssserver3d's myorien is the camera's)", "[unit][state]") {
  // walk_forward_rcss073.jsonl: the agent beams its torso to heading 0 every cycle from 5 to 115
  // while it turns its head; the real server's myorien follows the head
  std::ifstream in(std::string(GS_TEST_DATA_DIR) + "/walk_forward_rcss073.jsonl");
  REQUIRE(in.good());
  gs::agent::runtime::StateEstimator est(gs::model::nao_models().type(0));
  std::string line;
  std::getline(in, line);  // the run description
  double max_camera = 0.0, max_torso = 0.0;
  int seen = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["dir"] != "s2a") continue;
    auto p = gs::proto::parse_perception(j["text"].get<std::string>());
    REQUIRE(p);
    est.update(p.value());
    const int cycle = j["cycle"].get<int>();
    if (cycle < 8 || cycle > 115 || !p.value().vision || !p.value().vision->myorien) continue;
    const auto& s = est.state();
    REQUIRE(s.heading);
    REQUIRE(s.camera_heading);
    CHECK(*s.camera_heading == *p.value().vision->myorien);
    max_camera = std::max(max_camera, std::abs(*s.camera_heading));
    max_torso = std::max(max_torso, std::abs(*s.heading));
    ++seen;
  }
  CHECK(seen > 30);
  CHECK(max_camera * deg > 20.0);  // the head turned
  CHECK(max_torso * deg < 0.5);    // the torso did not (the recording's two decimals of hj1 and myorien)
}

namespace {
// a perception that carries only the clock, as the server prints it (%.2f)
gs::proto::Perception at(double now) {
  char text[64];
  std::snprintf(text, sizeof text, "(time (now %.2f))", now);
  auto p = gs::proto::parse_perception(text);
  REQUIRE(p);
  return p.value();
}
}  // namespace

TEST_CASE("the agent's clock counts cycles: the origin and the odd steps of rcssserver3d's float clock do not show",
          "[unit][state][clock]") {
  // rcssserver3d adds 0.02f to a float each cycle; from 1366.57 s one step in 512 prints 0.03
  // (a real recording: tests/data/gaitswarm_fast_walk_rcss073.jsonl, s2a message 215)
  std::vector<double> real;
  float t = 1366.57f;
  for (int i = 0; i < 700; ++i, t += 0.02f) real.push_back(static_cast<double>(t));
  int odd = 0;
  for (std::size_t i = 1; i < real.size(); ++i) {
    char a[32], b[32];
    std::snprintf(a, sizeof a, "%.2f", real[i - 1]);
    std::snprintf(b, sizeof b, "%.2f", real[i]);
    if (std::abs(std::stod(b) - std::stod(a) - 0.02) > 0.005) ++odd;
  }
  REQUIRE(odd >= 1);  // the float clock does step off the grid

  gs::agent::runtime::StateEstimator est_real(gs::model::nao_models().type(0)), est_exact(gs::model::nao_models().type(0));
  for (std::size_t i = 0; i < real.size(); ++i) {
    est_real.update(at(real[i]));
    est_exact.update(at(1130.02 + 0.02 * static_cast<double>(i)));
    REQUIRE(est_real.state().cycle == static_cast<long>(i));
    // bit for bit the same clock, whatever the server's reads
    REQUIRE(est_real.state().time == est_exact.state().time);
    REQUIRE(est_real.state().time == static_cast<double>(i) * 0.02);
  }
  CHECK(est_real.state().clock_irregular == odd);
  CHECK(est_exact.state().clock_irregular == 0);
  CHECK(est_real.state().server_time == Approx(real.back()).margin(0.006));

  // a real-time server that fell behind skips cycles: 0.04 s and more count as that many
  gs::agent::runtime::StateEstimator est(gs::model::nao_models().type(0));
  for (double now : {10.00, 10.02, 10.06, 10.07, 10.09, 10.15})  // +1, +2, +1 (0.01), +1, +3
    est.update(at(now));
  CHECK(est.state().cycle == 8);
  CHECK(est.state().time == 8 * 0.02);
  CHECK(est.state().clock_irregular == 1);  // the 0.01 step
}
