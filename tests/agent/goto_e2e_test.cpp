#include "agent/runtime/goto_walk.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "agent/runtime/trial.hpp"

#include "../support/sim_fixture.hpp"
#include "agent_e2e_support.hpp"

using namespace std::chrono_literals;
using gs::testing::SimFixture;
using gs::testing::server_torso;
using gs::testing::session_to;

TEST_CASE("goto walks the default gait to a point 1.5 m ahead and 0.5 m to the left", "[e2e][goto]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  gs::agent::runtime::GotoOptions o;
  o.start_x = -5.0;
  o.start_y = 0.0;
  o.target = {-3.5, 0.5};
  o.max_time = 30.0;
  const auto r = gs::agent::runtime::walk_to(session, &trainer, gs::agent::walk::gait_preset("default"), o);
  REQUIRE(r.error.empty());
  CHECK_FALSE(r.fell);
  REQUIRE(r.reached);
  // started where placed, the target 1.58 m away at 18.4 deg to the left
  CHECK((r.start - Eigen::Vector2d(-5.0, 0.0)).norm() < 0.05);
  CHECK(r.start_distance == Approx(std::hypot(1.5, 0.5)).margin(0.05));
  CHECK(r.start_bearing == Approx(std::atan2(0.5, 1.5)).margin(0.05));
  // arrived: the first sample within the radius is at the reported time; the robot stands at the
  // end no farther than the closing steps carry it, as the server sees it
  const auto at = std::find_if(r.path.begin(), r.path.end(), [&](const auto& s) { return s.distance <= 0.2; });
  REQUIRE(at != r.path.end());
  CHECK(at->t == Approx(r.time));
  CHECK((server_torso(sim) - o.target).norm() < 0.45);
  CHECK((r.end - server_torso(sim)).norm() < 0.05);
  // the default gait's top speed is Ds / (Ts + Td) = 0.08 / 0.24 = 0.33 m/s; with the start
  // phases and turning it cannot be faster, and it should not be three times slower
  CHECK(r.speed() < 0.34);
  CHECK(r.speed() > 0.11);
  // the path counts moves of 25 cm: at least the straight distance less the radius and one such move
  CHECK(r.path_length >= r.start_distance - 0.2 - 0.25);
  CHECK(r.path_length < 2.0 * r.start_distance);
  // turned left toward it at some point, never beyond the gait's limits
  bool turned_left = false;
  for (const auto& s : r.path) {
    CHECK(std::abs(s.request.turn) <= gs::agent::walk::gait_preset("default").turn_angle + 1e-12);
    CHECK(std::abs(s.request.lateral) <= 0.04 + 1e-12);
    turned_left = turned_left || s.request.turn > 0.0;
  }
  CHECK(turned_left);
  // x_f at about one double support per step
  CHECK(r.x_f.size() + 3 >= static_cast<std::size_t>(r.steps));
}

TEST_CASE("goto reports a target it cannot reach in time and rejects a target off the field", "[e2e][goto]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  gs::agent::runtime::GotoOptions o;
  o.start_x = -5.0;
  o.target = {5.0, 0.0};
  o.max_time = 2.0;
  const auto r = gs::agent::runtime::walk_to(session, &trainer, gs::agent::walk::gait_preset("default"), o);
  CHECK_FALSE(r.reached);
  CHECK(r.time >= 2.0);
  CHECK(r.time < 4.0);
  CHECK(r.speed() == 0.0);
  o.target = {20.0, 0.0};
  CHECK_THROWS_WITH(gs::agent::runtime::walk_to(session, &trainer, gs::agent::walk::gait_preset("default"), o),
                    Catch::Contains("off the 30 m x 20 m field"));
}

TEST_CASE("goto walks a fast gait as its trial does: the shipped fast gait 14.5 m ahead, at the trial's speed", "[e2e][goto]") {
  std::ifstream in(std::string(GS_GAITS_DIR) + "/forward_fast.json");
  REQUIRE(in);
  const auto gait = gs::agent::walk::gait_from_json(nlohmann::json::parse(in)["gait"]);
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  // goto to a point 14.5 m ahead: steered every step, it must not fall (the walk is the trial's:
  // the gait's kp, lead, prediction, arm posture and feedback)
  // NOTE: 1 m beside the centre spot, where the ball stays in BeforeKickOff (as on rcssserver3d)
  gs::agent::runtime::GotoOptions o;
  o.start_x = -7.5;
  o.start_y = 1.0;
  o.target = {7.0, 1.0};
  o.max_time = 30.0;
  const auto r = gs::agent::runtime::walk_to(session, &trainer, gait, o);
  REQUIRE(r.error.empty());
  CHECK_FALSE(r.fell);
  REQUIRE(r.reached);
  // and keeps most of the speed of the same gait's 10 s trial (the start phase and the stop
  // before the target cost time a trial does not have)
  gs::agent::runtime::TrialOptions t;
  t.start_x = -7.5;
  t.start_y = 1.0;
  const auto trial = gs::agent::runtime::run_trial(session, &trainer, gait, t);
  REQUIRE_FALSE(trial.fell);
  REQUIRE(trial.speed > 0.9);
  CHECK(r.speed() > 0.85 * trial.speed);
  CHECK(r.speed() < 1.05 * trial.speed);
  CHECK(r.path_length < 1.05 * r.start_distance);
}
