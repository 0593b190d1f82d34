#include "agent/runtime/goto_walk.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <tuple>
#include <vector>
#include <nlohmann/json.hpp>

#include "agent/runtime/trial.hpp"

#include "../support/sim_fixture.hpp"
#include "agent_e2e_support.hpp"

using namespace std::chrono_literals;
using gs::testing::SimFixture;
using gs::testing::server_torso;
using gs::testing::session_to;

namespace {

gs::agent::walk::GaitParams omni_gait() {
  std::ifstream in(std::string(GS_GAITS_DIR) + "/omni.json");
  REQUIRE(in);
  return gs::agent::walk::gait_from_json(nlohmann::json::parse(in)["gait"]);
}

// the disturbances of scripts/experiments/turning-test.py and waypoint-course.py
void disturb(gs::agent::runtime::GotoOptions& o, std::uint64_t seed) {
  o.perturb.seed = seed;
  o.perturb.heading = 3.0 * std::numbers::pi / 180.0;
  o.perturb.delay = 0.3;
  o.perturb.gyro_jitter = 0.01 * std::numbers::pi / 180.0;
}

// a simulator of the training world, a session with it and its trainer
struct OnSim {
  SimFixture sim{gs::testing::training_server(), gs::testing::training_world()};
  gs::agent::runtime::AgentSession session{session_to(sim)};
  gs::agent::runtime::Trainer trainer{"127.0.0.1", sim.monitor_port(), 2s};
};

}  // namespace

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

TEST_CASE("the omni gait walks Table 3's turning test at 90 and 180 deg with goto's defaults, disturbed, without a fall",
          "[e2e][goto]") {
  const auto gait = omni_gait();
  // the paper's step limits
  CHECK(gait.lateral_step == Approx(0.04));
  CHECK(gait.turn_angle == Approx(15.0 * std::numbers::pi / 180.0));
  OnSim on;
  auto& session = on.session;
  auto& trainer = on.trainer;
  // Table 3: 15 m from (-7.5, 3) to (7.5, 3), turned away by the initial angle; the disturbances
  // of scripts/experiments/turning-test.py (heading +-3 deg, up to 0.3 s more standing, GYR noise)
  // NOTE: measured there, 5 seeds each: 90 deg 17.11 s (0.871-0.882 m/s), 180 deg 18.20 s
  // (0.820-0.827 m/s), none fell, on rcssserver3d the same; the paper's 90 deg: 22.42 s, 0.669 m/s
  for (const auto& [angle, seed, slowest] : {std::tuple{90.0, 109001ull, 0.80}, std::tuple{180.0, 118001ull, 0.75}}) {
    CAPTURE(angle);
    gs::agent::runtime::GotoOptions o;
    o.start_x = -7.5;
    o.start_y = 3.0;
    o.start_heading = angle * std::numbers::pi / 180.0;
    o.target = {7.5, 3.0};
    o.max_time = 40.0;
    disturb(o, seed);
    const auto r = gs::agent::runtime::walk_to(session, &trainer, gait, o);
    REQUIRE(r.error.empty());
    CHECK_FALSE(r.fell);
    REQUIRE(r.reached);
    // the drawn heading is the start's: within 3 deg of the angle
    CHECK(std::abs(std::abs(r.start_bearing) - angle * std::numbers::pi / 180.0) < 3.5 * std::numbers::pi / 180.0);
    CHECK(15.0 / r.time > slowest);
    CHECK(15.0 / r.time > 0.669);
    // it turned on the way: the path is about the straight line's 15 m less the arrival radius
    // (it ends 0.2 m short) or longer, but not by much (measured: 14.99 m at 90 deg, seed 109001)
    CHECK(r.path_length > 15.0 - o.steer.arrive_radius);
    CHECK(r.path_length < 17.5);
  }
}

TEST_CASE("a course: the omni gait walks through a via point and turns 90 deg there without stopping or falling",
          "[e2e][goto]") {
  const auto gait = omni_gait();
  OnSim on;
  auto& session = on.session;
  auto& trainer = on.trainer;
  // one corner of the 4 m square of scripts/experiments/waypoint-course.py: 4 m along +x, then 4 m
  // along +y; disturbed as there (seed 101001: the square's first walk)
  gs::agent::runtime::GotoOptions o;
  o.start_x = -2.0;
  o.start_y = 1.0;
  o.via = {{2.0, 1.0}};
  o.target = {2.0, 5.0};
  o.max_time = 30.0;
  disturb(o, 101001);
  const auto r = gs::agent::runtime::walk_to(session, &trainer, gait, o);
  REQUIRE(r.error.empty());
  CHECK_FALSE(r.fell);
  REQUIRE(r.reached);
  CHECK(r.walks == 1);  // it did not stop at the corner
  CHECK(r.course_length == Approx(8.0).margin(0.05));
  CHECK(r.speed() == Approx(r.course_length / r.time));
  // the via point was passed on the way, and the samples' leg changes there, once
  REQUIRE(r.via_times.size() == 1);
  CHECK(r.via_times[0] > 3.0);
  CHECK(r.via_times[0] < r.time - 3.0);
  int changes = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    if (r.path[i].leg != r.path[i - 1].leg) {
      ++changes;
      CHECK(r.path[i].t >= r.via_times[0] - 1e-9);
    }
  }
  CHECK(changes == 1);
  CHECK(r.path.back().leg == 1);
  // NOTE: measured on the whole square (30 seeded walks, scripts/experiments/waypoint-course.py
  // seeds 1-3): 0.735-0.79 m/s, at most 0.24-0.39 m from the course (it swings wide of the corners)
  CHECK(r.speed() > 0.7);
  CHECK(r.deviation > 0.05);
  CHECK(r.deviation < 0.7);
  CHECK(r.path_length > 7.5);
  CHECK(r.path_length < 9.5);
  // a via point off the field is refused, by number
  o.via.push_back({0.0, 11.0});
  CHECK_THROWS_WITH(gs::agent::runtime::walk_to(session, &trainer, gait, o), Catch::Contains("via point 2"));
}

TEST_CASE("the omni gait turns 90 deg on the spot and stands within 5 deg of the heading, near the spot", "[e2e][goto]") {
  const auto gait = omni_gait();
  OnSim on;
  auto& session = on.session;
  auto& trainer = on.trainer;
  // NOTE: measured with seeds 1-10: all faced, 85.9-92.3 deg, 0.08-0.12 m from the spot (the feet
  // slip as they turn; the steps step back onto it), 2-8 walks, 3.3-14.8 s; none fell
  for (const double face : {90.0, -90.0}) {
    CAPTURE(face);
    gs::agent::runtime::GotoOptions o;
    o.start_x = 0.0;
    o.start_y = 3.0;
    o.target = {0.0, 3.0};
    o.face = face * std::numbers::pi / 180.0;
    o.max_time = 20.0;
    disturb(o, face > 0 ? 1 : 2);
    const auto r = gs::agent::runtime::walk_to(session, &trainer, gait, o);
    REQUIRE(r.error.empty());
    CHECK_FALSE(r.fell);
    CHECK(r.reached);
    REQUIRE(r.faced);
    CHECK(std::abs(r.end_heading - *o.face) <= o.face_tolerance + 1e-9);
    CHECK(r.end_distance < 0.2);
    // it turned by steps of at most S_theta: at least 90 / 15 of them
    CHECK(r.steps >= 6);
    CHECK(r.walked < 16.0);
  }
}

TEST_CASE("the omni gait stops within 10 cm of a point 4.1 m away and 14 deg aside", "[e2e][goto]") {
  const auto gait = omni_gait();
  OnSim on;
  auto& session = on.session;
  auto& trainer = on.trainer;
  // NOTE: measured with seeds 1-10 to (4, 4) and to (1, 1) from (0, 3): the walk closes 0.1-0.2 m
  // from the point, one to three walks of small steps bring it within 0.1 m (0.015-0.094 m); one of
  // the 20, seed 9 to (1, 1), fell in such a walk
  gs::agent::runtime::GotoOptions o;
  o.start_x = 0.0;
  o.start_y = 3.0;
  o.target = {4.0, 4.0};
  o.stop_radius = 0.1;
  o.max_time = 30.0;
  disturb(o, 3);
  const auto r = gs::agent::runtime::walk_to(session, &trainer, gait, o);
  REQUIRE(r.error.empty());
  CHECK_FALSE(r.fell);
  REQUIRE(r.reached);
  CHECK(r.stopped);
  CHECK(r.end_distance <= 0.1);
  CHECK(r.walks <= 3);
  CHECK(r.time < 6.0);
  // without stop_radius the same walk ends where its closing step puts it
  o.stop_radius.reset();
  const auto loose = gs::agent::runtime::walk_to(session, &trainer, gait, o);
  CHECK_FALSE(loose.fell);
  CHECK(loose.walks == 1);
  CHECK(loose.end_distance > 0.1);
}

TEST_CASE("from fast forward walking into a 45 deg turn: the omni gait keeps its speed and does not fall", "[e2e][goto]") {
  const auto gait = omni_gait();
  OnSim on;
  auto& session = on.session;
  auto& trainer = on.trainer;
  // 6 m straight to (0, 3) at full speed, then 4 m at 45 deg to the left (not a corner: no slowing)
  // NOTE: measured with seeds 1-5: 0.873-0.896 m/s over the 10 m, 0.31-0.36 m at most off the
  // course, the via point passed at 6.1-6.3 s; none fell
  gs::agent::runtime::GotoOptions o;
  o.start_x = -6.0;
  o.start_y = 3.0;
  o.via = {{0.0, 3.0}};
  o.target = {4.0 * std::cos(std::numbers::pi / 4.0), 3.0 + 4.0 * std::sin(std::numbers::pi / 4.0)};
  o.max_time = 30.0;
  disturb(o, 4);
  const auto r = gs::agent::runtime::walk_to(session, &trainer, gait, o);
  REQUIRE(r.error.empty());
  CHECK_FALSE(r.fell);
  REQUIRE(r.reached);
  CHECK(r.walks == 1);
  REQUIRE(r.via_times.size() == 1);
  CHECK(r.via_times[0] > 5.0);
  CHECK(r.via_times[0] < 7.5);
  CHECK(r.speed() > 0.8);
  CHECK(r.deviation < 0.5);
  // the turn: from facing +x to facing 45 deg, within the yaw sway of a stride
  CHECK(std::abs(r.path.back().heading - std::numbers::pi / 4.0) < 12.0 * std::numbers::pi / 180.0);
}

TEST_CASE("goto's start disturbances: the drawn heading is walked from, a jolt or a clock step is refused", "[e2e][goto]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  gs::agent::runtime::GotoOptions o;
  o.start_x = -5.0;
  o.target = {-4.0, 0.0};
  o.max_time = 20.0;
  o.perturb.heading = 0.1;
  o.perturb.delay = 0.2;
  o.perturb.gyro_jitter = 0.01 * std::numbers::pi / 180.0;
  const auto gait = gs::agent::walk::gait_preset("default");
  // the first seeds that turn the start well to the left and well to the right
  std::vector<std::uint64_t> seeds;
  for (int side : {1, -1})
    for (std::uint64_t seed = 1; seed < 100; ++seed) {
      o.perturb.seed = seed;
      if (side * gs::agent::runtime::draw_perturbation(o.perturb, o.max_time).heading > 0.05) {
        seeds.push_back(seed);
        break;
      }
    }
  REQUIRE(seeds.size() == 2);
  for (std::uint64_t seed : seeds) {
    CAPTURE(seed);
    o.perturb.seed = seed;
    const auto draws = gs::agent::runtime::draw_perturbation(o.perturb, o.max_time);
    const auto r = gs::agent::runtime::walk_to(session, &trainer, gait, o);
    REQUIRE(r.error.empty());
    CHECK(r.reached);
    // the target lies straight ahead of the undisturbed start: its bearing is minus the drawn heading
    CHECK(r.start_bearing == Approx(-draws.heading).margin(0.01));
  }
  o.perturb.jolt = 0.1;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_to(session, &trainer, gait, o), Catch::Contains("perturb.jolt"));
  o.perturb.jolt = 0.0;
  o.perturb.clock_step = 0.01;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_to(session, &trainer, gait, o), Catch::Contains("perturb.clock_step"));
}
