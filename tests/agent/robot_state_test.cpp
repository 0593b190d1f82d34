#include "agent/runtime/robot_state.hpp"

#include <catch2/catch.hpp>
#include <cmath>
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
  gs::agent::StateEstimator est(gs::model::nao_models().type(0));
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
