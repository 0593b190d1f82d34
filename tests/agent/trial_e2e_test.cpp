#include "agent/runtime/trial.hpp"
#include "agent/runtime/session.hpp"
#include "agent/runtime/trainer.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>
#include <unistd.h>

#include "../support/sim_fixture.hpp"
#include "agent_e2e_support.hpp"
#include "agent/runtime/walk_objective.hpp"

using namespace std::chrono_literals;
using gs::testing::SimFixture;
using gs::testing::server_torso;
using gs::testing::session_to;

namespace {
// one trial of the default gait on a fresh server and connection
auto default_gait_on_a_fresh_server(const gs::agent::runtime::TrialOptions& options) {
    SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
    gs::agent::runtime::AgentSession session(session_to(sim));
    gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  const auto r = gs::agent::runtime::run_trial(session, &trainer, gs::agent::walk::gait_preset("default"), options);
  REQUIRE(r.error.empty());
  return r;
}
}  // namespace

TEST_CASE("a robot holding the standing pose stands for 10 simulated seconds", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  CHECK(trainer.supports_reset());

  // placed and settled, then the standing pose held for 10 s: the torso stays put, the feet
  // carry the weight (4.607 kg * 9.81)
  std::vector<double> heights, forces;
  const bool standing = gs::agent::runtime::stand_still(session, &trainer, gs::agent::walk::gait_preset("default"),
                                               gs::agent::runtime::TrialOptions{}, 10.0, [&](const gs::agent::runtime::RobotLink& a) {
    const auto& s = a.state();
    if (a.estimator().torso_height()) heights.push_back(*a.estimator().torso_height());
    if (s.left_foot && s.right_foot) forces.push_back(s.left_foot->force.z() + s.right_foot->force.z());
    return true;
  });
  CHECK(standing);
  REQUIRE(heights.size() > 400);
  const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
  CHECK(*hi - *lo < 0.005);
  CHECK(*lo > 0.30);
  REQUIRE(forces.size() > 400);
  for (double f : forces) CHECK(f == Approx(4.607 * 9.81).epsilon(0.02));
}

TEST_CASE("the default gait walks forward without falling, f_dis agrees with ground truth", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  const auto gait = gs::agent::walk::gait_preset("default");

  // where a trial starts: place and settle (a trial that walks no time); the world waits for our
  // (syn), so the server's torso now is where the trial measured its start and end
  gs::agent::runtime::TrialOptions still;
  still.duration = 0.02;
  still.request = gs::agent::walk::StepRequest{0.0, 0.0, 0.0};
  const auto s = gs::agent::runtime::run_trial(session, &trainer, gait, still);
  const Eigen::Vector2d truth_start = server_torso(sim);
  CHECK((s.start - truth_start).norm() < 0.01);
  CHECK((s.end - truth_start).norm() < 0.01);
  // the first trial after connecting is placed too (the server tells the agent its number a
  // cycle after init; the server drops a new robot far from the trial's start)
  CHECK((s.start - Eigen::Vector2d(still.start_x, still.start_y)).norm() < 0.05);

  // the walk: 10 s, as the paper; the trainer's reset puts the robot back to the same start
  gs::agent::runtime::TrialOptions options;
  const auto r = gs::agent::runtime::run_trial(session, &trainer, gait, options);
  REQUIRE(r.error.empty());
  CHECK_FALSE(r.fell);
  CHECK(r.walked == Approx(10.0).margin(0.05));
  CHECK(r.steps >= 30);
  const Eigen::Vector2d truth_end = server_torso(sim);
  CHECK((r.start - truth_start).norm() < 0.02);
  CHECK((r.end - truth_end).norm() < 0.02);
  CHECK(r.terms.f_dis == Approx((truth_end - truth_start).norm()).margin(0.02));
  // forward: along +x from the start pose
  CHECK(truth_end.x() - truth_start.x() > 1.5);
  CHECK(std::abs(truth_end.y() - truth_start.y()) < 0.5 * (truth_end.x() - truth_start.x()));
  CHECK(r.speed == Approx(r.terms.f_dis / r.walked));
}

TEST_CASE("trials in a row start from the same reset state", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  gs::agent::runtime::TrialOptions options;
  options.duration = 3.0;
  const auto gait = gs::agent::walk::gait_preset("default");
  const auto a = gs::agent::runtime::run_trial(session, &trainer, gait, options);
  // a fall in between must not change the next trial
  const auto fall = gs::agent::runtime::run_trial(session, &trainer, gs::agent::walk::gait_preset("table2"), options);
  const auto b = gs::agent::runtime::run_trial(session, &trainer, gait, options);
  CHECK(fall.fell);
  CHECK(a.terms.f_dis == Approx(b.terms.f_dis).margin(0.03));
  CHECK(a.fell == b.fell);
}

TEST_CASE("a fall is detected and penalised", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  gs::agent::runtime::TrialOptions options;
  // Table 2's gait is beyond the simulated NAO's joint range at our height convention: it falls
  const auto r = gs::agent::runtime::run_trial(session, &trainer, gs::agent::walk::gait_preset("table2"), options);
  CHECK(r.fell);
  CHECK(r.walked < options.duration);
  CHECK(r.terms.f_falling == options.fitness.fall_penalty);
  CHECK(r.terms.F == Approx(options.fitness.gamma1 * r.terms.f_dis - options.fitness.gamma2 * r.terms.f_zmp -
                            options.fitness.gamma3 * r.terms.f_shake - options.fitness.fall_penalty));
  // the robot really is down, by the server's account, once it has finished falling
  for (int c = 0; c < 50; ++c) session.step(std::vector<gs::proto::HingeCommand>{});
  const double torso_z = sim.on_world([](const gs::sim::physics::World& w) { return w.body_state(w.robots().at(0), 0).pos.z(); });
  const double up_z = sim.on_world([](const gs::sim::physics::World& w) { return w.body_state(w.robots().at(0), 0).rot(2, 2); });
  CHECK((torso_z < 0.25 || up_z < 0.6));
}

TEST_CASE("a server that disappears mid-trial ends the trial with an error, not a hang", "[e2e][trial]") {
  auto sim = std::make_unique<SimFixture>(gs::testing::training_server(), gs::testing::training_world());
  auto opts = session_to(*sim);
  opts.cycle_timeout = 1000ms;
  gs::agent::runtime::AgentSession session(opts);
  std::thread killer([&] {
    std::this_thread::sleep_for(150ms);
    sim->stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  gs::agent::runtime::TrialOptions options;
  options.duration = 60.0;
  CHECK_THROWS_AS(gs::agent::runtime::run_trial(session, nullptr, gs::agent::walk::gait_preset("default"), options), gs::net::NetError);
  CHECK(std::chrono::steady_clock::now() - t0 < 5s);
  killer.join();
}

TEST_CASE("the walk objective scores a position as -F of its gait", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  nlohmann::json oc = {{"gait", "default"}, {"trial", {{"duration", 2.0}, {"settle", 0.5}}}};
  auto config = gs::agent::runtime::walk_objective_config({"Ds", "Ts"}, oc);
  gs::agent::runtime::WalkObjective objective(session_to(sim), sim.monitor_port(), config);
  const std::vector<double> position{0.06, 0.22};
  const auto gait = objective.gait_at(position);
  CHECK(gait.step_length == 0.06);
  CHECK(gait.step_period == 0.22);
  CHECK(gait.swing_height == gs::agent::walk::gait_preset("default").swing_height);
  const double value = objective(position);
  CHECK(value == -objective.last().terms.F);
  CHECK(objective.last().walked == Approx(2.0).margin(0.05));
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"nope"}, oc), Catch::Contains("nope"));
}

TEST_CASE("a particle waiting for its swarm keeps the sync-mode world going", "[e2e][trial]") {
  gs::sim::net::ServerOptions server = gs::testing::training_server();
  server.sync_timeout = 500ms;
  SimFixture sim(server, gs::testing::training_world());
  nlohmann::json oc = {{"gait", "default"}, {"trial", {{"duration", 2.0}, {"settle", 0.5}}}};
  auto config = gs::agent::runtime::walk_objective_config({"Ds"}, oc);
  gs::agent::runtime::WalkObjective a(session_to(sim), sim.monitor_port(), config);
  gs::agent::runtime::WalkObjective b(session_to(sim), sim.monitor_port(), config);
  // one evaluates while the other waits; neither is silent long enough to be dropped
  const auto t0 = std::chrono::steady_clock::now();
  (void)a(std::vector<double>{0.06});
  (void)b(std::vector<double>{0.06});
  (void)a(std::vector<double>{0.07});
  CHECK(std::chrono::steady_clock::now() - t0 < 5s);
  CHECK(a.last().error.empty());
  CHECK(b.last().walked == Approx(2.0).margin(0.05));
  CHECK(sim.on_world([](const gs::sim::physics::World& w) { return w.robots().size(); }) == 2);
  CHECK_THAT(sim.logged(), !Catch::Contains("dropping"));
}

TEST_CASE("a fall ends the trial at once: a falling gait costs a fraction of a full trial's cycles", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  gs::agent::runtime::TrialOptions options;
  options.duration = 6.0;
  options.settle = 0.5;
  const auto walks = gs::agent::runtime::run_trial(session, &trainer, gs::agent::walk::gait_preset("default"), options);
  const auto falls = gs::agent::runtime::run_trial(session, &trainer, gs::agent::walk::gait_preset("table2"), options);
  REQUIRE_FALSE(walks.fell);
  REQUIRE(falls.fell);
  // the walk part of a trial is duration / 20 ms cycles; placing and settling add the rest
  const long overhead = walks.cycles - std::lround(options.duration / 0.02);
  CHECK(overhead > 0);
  CHECK(overhead < 150);
  CHECK(falls.cycles == Approx(overhead + std::lround(falls.walked / 0.02)).margin(5));
  CHECK(falls.cycles < walks.cycles / 2);
  CHECK(falls.diagnostics.cycles < walks.diagnostics.cycles / 2);
}

TEST_CASE("a trial's diagnostics: the default gait's leg joints follow their targets, the plan's speed", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  gs::agent::runtime::AgentSession session(session_to(sim));
  gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  gs::agent::runtime::TrialOptions options;
  options.duration = 3.0;
  auto gait = gs::agent::walk::gait_preset("default");
  const auto plain = gs::agent::runtime::run_trial(session, &trainer, gait, options);
  const auto& d = plain.diagnostics;
  CHECK(d.cycles == Approx(options.duration / 0.02).margin(2));
  // x_f of Eq. 21 at about one double support per step; f_shake counts those off the threshold
  CHECK(plain.x_f.size() + 3 >= static_cast<std::size_t>(plain.steps));
  const auto off = std::count_if(plain.x_f.begin(), plain.x_f.end(), [&](double xf) {
    return !(std::abs(xf) < options.fitness.shake_threshold);
  });
  CHECK(plain.terms.f_shake == Approx(static_cast<double>(off) * options.fitness.shake_penalty));
  for (double xf : plain.x_f) CHECK(std::abs(xf) < 0.15);
  CHECK(d.speed_planned == Approx(gait.step_length / (gait.step_period + gait.double_support)));
  CHECK(d.joints[3].name == "llj4");
  CHECK(d.zmp_samples > 100);
  CHECK(d.unreachable == 0);
  // the roll joints hardly move in a straight walk; the pitch joints lag their targets
  CHECK(d.joints[1].rms < 0.05);
  CHECK(d.joints[3].rms > d.joints[1].rms);
  // the same gait with the targets two cycles ahead and the command in flight predicted
  gait.lead = 0.04;
  gait.predict = 1.0;
  const auto compensated = gs::agent::runtime::run_trial(session, &trainer, gait, options);
  CHECK_FALSE(compensated.fell);
  CHECK(compensated.diagnostics.tracking_rms < 0.6 * d.tracking_rms);
}

TEST_CASE("an evaluation of R perturbed trials scores their mean F, the same seeds give the same F", "[e2e][trial]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  nlohmann::json oc = {{"gait", "default"},
                       {"trial", {{"duration", 1.5}, {"settle", 0.3}, {"repeats", 3},
                                  {"perturb", {{"seed", 7}, {"heading_deg", 5}, {"delay", 0.3}}}}}};
  auto config = gs::agent::runtime::walk_objective_config({"Ds"}, oc);
  CHECK(config.repeats == 3);
  CHECK(config.trial.perturb.seed == 7);
  gs::agent::runtime::WalkObjective objective(session_to(sim), sim.monitor_port(), config);
  const double a = objective(std::vector<double>{0.07});
  const auto scores = objective.last_scores();
  REQUIRE(scores.size() == 3);
  CHECK(a == Approx(-(scores[0] + scores[1] + scores[2]) / 3.0));
  // the perturbations differ between the three trials, and repeat for the next evaluation
  CHECK((scores[0] != scores[1] || scores[1] != scores[2]));
  (void)objective(std::vector<double>{0.07});
  for (std::size_t i = 0; i < 3; ++i) CHECK(objective.last_scores()[i] == Approx(scores[i]).margin(0.02));
  // bad keys are named
  nlohmann::json bad = oc;
  bad["trial"]["repeat"] = 2;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("repeat"));
  bad = oc;
  bad["trial"]["repeats"] = 0;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("repeats"));
  bad = oc;
  bad["trial"]["perturb"]["jolt"] = 2.0;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("jolt"));
}

TEST_CASE("a walk-to-targets evaluation walks to each point and scores their mean speed toward them", "[e2e][trial][goto]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  // from (-5, 0) facing +x: a point 1 m ahead and one 1 m away 60 deg to the left
  nlohmann::json oc = {{"gait", "default"},
                       {"trial", {{"x", -5.0}, {"y", 0.0}, {"settle", 0.5}, {"target_time", 12.0},
                                  {"targets", {{{"distance", 1.0}, {"bearing_deg", 0.0}},
                                               {{"distance", 1.0}, {"bearing_deg", 60.0}}}}}}};
  auto config = gs::agent::runtime::walk_objective_config({"Ds"}, oc);
  REQUIRE(config.targets.size() == 2);
  CHECK(config.targets[1].bearing == Approx(60.0 * std::numbers::pi / 180.0));
  gs::agent::runtime::WalkObjective objective(session_to(sim), sim.monitor_port(), config);
  const double value = objective(std::vector<double>{0.08});
  const auto scores = objective.last_scores();
  REQUIRE(scores.size() == 2);
  CHECK(value == Approx(-(scores[0] + scores[1]) / 2.0));
  CHECK_FALSE(objective.last().fell);
  // both reached (a score above 1 m / 12 s), each at most at the gait's top speed
  // Ds / (Ts + Td) = 0.33 m/s. NOTE: which of the two is faster is not a rule: the straight walk
  // closes one step short of its point and starts again from a stand (two walks), so it took
  // 5.5 s for 1 m, and the turning one 4.7 s after the walk driver (issue 21) started the walk
  // from the placement itself (before: 6.5 s, after a one-cycle walk on the spot)
  CHECK(scores[0] > 1.0 / 12.0);
  CHECK(scores[0] < 0.34);
  CHECK(scores[1] > 1.0 / 12.0);
  CHECK(scores[1] < 0.34);
  // the robot ends at the second point, as the server sees it
  const Eigen::Vector2d second(-5.0 + std::cos(std::numbers::pi / 3), std::sin(std::numbers::pi / 3));
  CHECK((server_torso(sim) - second).norm() < 0.45);
  // bad target lists are named
  nlohmann::json bad = oc;
  bad["trial"]["targets"] = nlohmann::json::array();
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("targets"));
  bad = oc;
  bad["trial"]["targets"][0]["distance"] = 0.0;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("targets[0].distance"));
  bad = oc;
  bad["trial"]["targets"][1]["bearing"] = 10.0;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("targets[1].bearing"));
  bad = oc;
  bad["trial"]["perturb"] = {{"seed", 1}, {"jolt", 2.0}};
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("perturb.jolt"));
  bad = oc;
  bad["trial"]["targets"][0]["via"] = {{{"distance", 0.5}, {"bearing", 0.0}}};
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("targets[0].via[0].bearing"));
  bad = oc;
  bad["trial"]["targets"][1]["via"] = {{{"distance", -1.0}}};
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("targets[1].via[0].distance"));
  bad = oc;
  bad["trial"]["stop_radius"] = 0.001;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("stop_radius"));
  bad = oc;
  bad["trial"]["steer"] = {{"turn_gain", 2.0}};
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("turn_gain"));
  // the slow-down before a target is a steering key too
  auto slow = oc;
  slow["trial"]["steer"] = {{"slow_time", 0.5}, {"slow_min", 0.4}};
  const auto sc = gs::agent::runtime::walk_objective_config({"Ds"}, slow);
  CHECK(sc.steer.slow_time == 0.5);
  CHECK(sc.steer.slow_min == 0.4);
  bad = oc;
  bad["trial"]["steer"] = {{"slow_time", -1.0}};
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("slow_time"));
}

TEST_CASE("walks to targets repeated under seeded start disturbances, through via points, stopping on the point",
          "[e2e][trial][goto]") {
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  // the omni gait from (0, 6) facing +x: a point 3 m away 90 deg to the right (the robot turned
  // away from it, as in Table 3's start) and one 3 m ahead reached through a point 1.5 m ahead and
  // 0.5 m to the left (a curved path); each walked twice with seeded start disturbances
  std::ifstream in(std::string(GS_GAITS_DIR) + "/omni.json");
  REQUIRE(in);
  nlohmann::json oc = {{"gait", nlohmann::json::parse(in)["gait"]},
                       {"trial", {{"x", 0.0}, {"y", 6.0}, {"settle", 0.5}, {"target_time", 15.0}, {"repeats", 2},
                                  {"perturb", {{"seed", 7}, {"heading_deg", 3.0}, {"delay", 0.3}, {"gyro_jitter_deg", 0.01}}},
                                  {"targets", {{{"distance", 3.0}, {"bearing_deg", -90.0}},
                                               {{"distance", 3.0}, {"bearing_deg", 0.0},
                                                {"via", {{{"distance", std::hypot(1.5, 0.5)},
                                                          {"bearing_deg", std::atan2(0.5, 1.5) * 180.0 / std::numbers::pi}}}}}}}}}};
  auto config = gs::agent::runtime::walk_objective_config({"Ds"}, oc);
  REQUIRE(config.targets.size() == 2);
  REQUIRE(config.targets[1].via.size() == 1);
  CHECK(config.targets[1].via[0].second == Approx(std::atan2(0.5, 1.5)));
  const double ds = config.base.step_length;
  gs::agent::runtime::WalkObjective objective(session_to(sim), sim.monitor_port(), config);
  const double value = objective(std::vector<double>{ds});
  auto scores = objective.last_scores();
  // two targets x two repeats, F their mean
  REQUIRE(scores.size() == 4);
  CHECK(value == Approx(-(scores[0] + scores[1] + scores[2] + scores[3]) / 4.0));
  CHECK_FALSE(objective.last().fell);
  // every walk reached (a score above 3 m / 15 s), none faster than the gait's own speed; the
  // curved one is scored on its course (3.16 m), not on the straight 3 m
  for (double s : scores) {
    CHECK(s > 3.0 / 15.0);
    CHECK(s < 1.0);
  }
  // the same seeds give the same walks (NOTE: to 1e-5, not bit for bit: the first walk of an
  // evaluation starts from the stand the last one left, measured 0.58816769 against 0.58816521;
  // the other three identical); another seed others
  CHECK(objective(std::vector<double>{ds}) == Approx(value).epsilon(1e-5));
  const auto again = objective.last_scores();
  REQUIRE(again.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) CHECK(again[i] == Approx(scores[i]).epsilon(1e-5));
  oc["trial"]["perturb"]["seed"] = 8;
  gs::agent::runtime::WalkObjective other(session_to(sim), sim.monitor_port(),
                                         gs::agent::runtime::walk_objective_config({"Ds"}, oc));
  CHECK(other(std::vector<double>{ds}) != value);
  // stopping on the point: slower (the time is until the robot stands within 0.1 m), still reached
  oc["trial"]["perturb"]["seed"] = 7;
  oc["trial"]["stop_radius"] = 0.1;
  oc["trial"]["repeats"] = 1;
  oc["trial"]["targets"] = {{{"distance", 3.0}, {"bearing_deg", -90.0}}};
  gs::agent::runtime::WalkObjective stopping(session_to(sim), sim.monitor_port(),
                                            gs::agent::runtime::walk_objective_config({"Ds"}, oc));
  (void)stopping(std::vector<double>{ds});
  REQUIRE(stopping.last_scores().size() == 1);
  CHECK(stopping.last_scores()[0] > 3.0 / 15.0);
  CHECK(stopping.last_scores()[0] < scores[0]);
}

TEST_CASE("a trial on gaitswarm-sim with rcssserver3d's float clock from 1366.57 s scores as on the exact clock, bit for bit",
          "[e2e][trial][clock]") {
  // the clock of a free-running rcssserver3d (docs/transfer.md): it stepped 0.03 s once in the
  // recording; the old agent, timed by it, walked another walk there
  auto trial = [](gs::sim::physics::WorldOptions world) {
    SimFixture sim(gs::testing::training_server(), world);
    gs::agent::runtime::AgentSession session(session_to(sim));
    gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
    gs::agent::runtime::TrialOptions o;
    o.duration = 10.0;  // with placing and settling over 600 cycles: at least one odd step in 512
    const auto r = gs::agent::runtime::run_trial(session, &trainer, gs::agent::walk::gait_preset("default"), o);
    REQUIRE(r.error.empty());
    return r;
  };
  auto world = gs::testing::training_world();
  const auto exact = trial(world);
  world.clock = gs::sim::physics::ClockMode::float32;
  world.clock_origin = 1366.57;
  const auto real = trial(world);
  CHECK(real.server_clock > 1366.57);
  CHECK(exact.server_clock < 100.0);
  CHECK(real.clock_irregular >= 1);   // it did step off the 20 ms grid during the trial
  CHECK(exact.clock_irregular == 0);
  CHECK(real.terms.F == exact.terms.F);
  CHECK(real.terms.f_dis == exact.terms.f_dis);
  CHECK(real.cycles == exact.cycles);
}

TEST_CASE("disturbed trials (GYR jitter, one clock step) repeat for a seed and change the walk, and nudges parse or are named",
          "[e2e][trial]") {
  nlohmann::json oc = {{"gait", "default"},
                       {"trial", {{"duration", 3.0}, {"settle", 0.3}, {"repeats", 1},
                                  {"perturb", {{"seed", 11}, {"gyro_jitter_deg", 0.01}, {"clock_step", 0.01}}}}}};
  auto config = gs::agent::runtime::walk_objective_config({"Ds"}, oc);
  CHECK(config.trial.perturb.gyro_jitter == Approx(0.01 * std::numbers::pi / 180.0));
  CHECK(config.trial.perturb.clock_step == 0.01);
  // one trial on a fresh server and connection is deterministic (an objective's idle thread
  // between evaluations is not: it steps the world as long as the thread runs)
  const auto trial = default_gait_on_a_fresh_server;
  const auto a = trial(config.trial);
  const auto again = trial(config.trial);
  CHECK(again.terms.F == a.terms.F);  // the same draws, the same walk, bit for bit
  CHECK(again.end == a.end);
  nlohmann::json plain_oc = oc;
  plain_oc["trial"]["perturb"] = {{"seed", 11}};
  const auto plain = trial(gs::agent::runtime::walk_objective_config({"Ds"}, plain_oc).trial);
  CHECK(plain.terms.F != a.terms.F);  // the disturbances reach the walk
  CHECK(plain.end != a.end);

  nlohmann::json bad = oc;
  bad["trial"]["perturb"]["clock_step"] = 0.5;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("clock_step"));
  bad = oc;
  bad["trial"]["perturb"]["gyro_jitter_deg"] = -1.0;
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ds"}, bad), Catch::Contains("gyro_jitter"));

  using gs::agent::runtime::Nudge;
  const Nudge g = Nudge::parse("gyro:0.01deg@2.5");
  CHECK(g.kind == Nudge::Kind::gyro);
  CHECK(g.size == Approx(0.01 * std::numbers::pi / 180.0));
  CHECK(g.at == 2.5);
  CHECK(Nudge::parse("command:1e-12@1").size == 1e-12);
  CHECK(Nudge::parse("clock:-0.01@3").kind == Nudge::Kind::clock);
  CHECK_THROWS_WITH(Nudge::parse("gyro:0.01"), Catch::Contains("KIND:SIZE@TIME"));
  CHECK_THROWS_WITH(Nudge::parse("push:1@2"), Catch::Contains("'push'"));
  CHECK_THROWS_WITH(Nudge::parse("gyro:abc@2"), Catch::Contains("'abc'"));
}

TEST_CASE("a trial that holds its line steers back onto it, the paper's trial walks on where it points", "[e2e][trial]") {
  using namespace gs::agent::runtime;
  SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
  AgentSession session(session_to(sim));
  Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
  const auto gait = gs::agent::walk::gait_preset("default");
  constexpr double deg = std::numbers::pi / 180.0;
  // a start turned off the line (along heading 0) by a drawn 5-8 deg
  TrialOptions plain;
  plain.settle = 1.0;
  plain.perturb.heading = 8.0 * deg;
  plain.perturb.delay = 0.0;
  double drawn = 0.0;
  for (plain.perturb.seed = 1; std::abs(drawn) < 5.0 * deg; ++plain.perturb.seed)
    drawn = draw_perturbation(plain.perturb, plain.duration).heading;
  --plain.perturb.seed;
  REQUIRE(draw_perturbation(plain.perturb, plain.duration).heading == drawn);
  const TrialResult a = run_trial(session, &trainer, gait, plain);
  TrialOptions held = plain;
  held.hold_line = LineHold{};
  const TrialResult b = run_trial(session, &trainer, gait, held);
  REQUIRE(a.error.empty());
  REQUIRE(b.error.empty());
  CHECK_FALSE(a.fell);
  CHECK_FALSE(b.fell);
  // the line offset is the end's lateral distance from the start along heading 0
  CHECK(a.line_offset == Approx(a.end.y() - a.start.y()).margin(1e-12));
  // the plain trial: off the line on the drawn side, by about f_dis sin(drawn)
  CHECK(a.line_offset * drawn > 0.0);
  CHECK(std::abs(a.line_offset) > 0.5 * a.terms.f_dis * std::sin(std::abs(drawn)));
  // holding the line: back on it, having walked about as far
  CHECK(std::abs(b.line_offset) < 0.3 * std::abs(a.line_offset));
  CHECK(b.terms.f_dis > 0.9 * a.terms.f_dis);
}

TEST_CASE("hold_line in a run config and in trial options: its keys, and what it refuses, named", "[unit]") {
  using gs::agent::runtime::walk_objective_config;
  nlohmann::json oc = {{"gait", "default"}, {"trial", {{"hold_line", true}}}};
  auto c = walk_objective_config({"Ds"}, oc);
  REQUIRE(c.trial.hold_line);
  CHECK(c.trial.hold_line->lookahead == gs::agent::runtime::LineHold{}.lookahead);
  oc["trial"]["hold_line"] = {{"lookahead", 2.5}, {"turn_gain", 0.3}};
  c = walk_objective_config({"Ds"}, oc);
  CHECK(c.trial.hold_line->lookahead == 2.5);
  CHECK(c.trial.hold_line->turn_gain == 0.3);
  oc["trial"]["hold_line"] = false;
  CHECK_FALSE(walk_objective_config({"Ds"}, oc).trial.hold_line);
  oc["trial"]["hold_line"] = {{"lookahead", 0.1}};
  CHECK_THROWS_WITH(walk_objective_config({"Ds"}, oc), Catch::Contains("hold_line.lookahead"));
  oc["trial"]["hold_line"] = {{"look", 1.0}};
  CHECK_THROWS_WITH(walk_objective_config({"Ds"}, oc), Catch::Contains("hold_line.look"));
  oc["trial"]["hold_line"] = "yes";
  CHECK_THROWS_WITH(walk_objective_config({"Ds"}, oc), Catch::Contains("hold_line must be"));
  oc["trial"]["hold_line"] = true;
  oc["trial"]["lateral"] = 0.02;
  CHECK_THROWS_WITH(walk_objective_config({"Ds"}, oc), Catch::Contains("straight forward walk"));
  oc["trial"].erase("lateral");
  oc["trial"]["targets"] = {{{"distance", 3.0}, {"bearing_deg", 30.0}}};
  CHECK_THROWS_WITH(walk_objective_config({"Ds"}, oc), Catch::Contains("walks to targets steer themselves"));
}

TEST_CASE("a move start (rcssserver3d's start) reaches the walk and does not depend on the walk before it",
          "[e2e][trial]") {
  using gs::agent::runtime::walk_objective_config;
  nlohmann::json oc = {{"gait", "default"}, {"trial", {{"duration", 3.0}, {"settle", 0.5}, {"start", "move"}}}};
  const auto options = walk_objective_config({"Ds"}, oc).trial;
  REQUIRE(options.move_start);
  const auto fresh = default_gait_on_a_fresh_server;
  const auto moved = fresh(options);
  auto reset_only = options;
  reset_only.move_start = false;
  const auto reset = fresh(reset_only);
  // set down while moving is another start than standing still: another walk
  CHECK(moved.terms.F != reset.terms.F);
  CHECK(moved.end != reset.end);
  // a trial after a turning walk that ended elsewhere walks as one after a straight walk (the first
  // trial on a connection differs from later ones in the last digits, with either start: each
  // series begins with one). Without the reset first, the move set the robot down as the walk
  // before left its joints: a start that differed by millimetres
  auto series = [&](const gs::agent::runtime::TrialOptions& between) {
    SimFixture sim(gs::testing::training_server(), gs::testing::training_world());
    gs::agent::runtime::AgentSession session(session_to(sim));
    gs::agent::runtime::Trainer trainer("127.0.0.1", sim.monitor_port(), 2s);
    const auto gait = gs::agent::walk::gait_preset("default");
    for (const auto* o : {&options, &between}) REQUIRE(gs::agent::runtime::run_trial(session, &trainer, gait, *o).error.empty());
    const auto r = gs::agent::runtime::run_trial(session, &trainer, gait, options);
    REQUIRE(r.error.empty());
    return r;
  };
  auto turning = options;
  turning.request.turn = 0.2;
  const auto after_turn = series(turning);
  const auto after_straight = series(options);
  CHECK(after_turn.terms.F == Approx(after_straight.terms.F).margin(1e-9));
  CHECK((after_turn.end - after_straight.end).norm() < 1e-9);
  CHECK(after_turn.terms.F == Approx(moved.terms.F).margin(0.01));  // and near the first trial's walk

  oc["trial"]["start"] = "drop";
  CHECK_THROWS_WITH(walk_objective_config({"Ds"}, oc), Catch::Contains("objective_config.trial.start must be"));
  oc["trial"]["start"] = "reset";
  CHECK_FALSE(walk_objective_config({"Ds"}, oc).trial.move_start);
}

TEST_CASE("a run config's base gait may be a best.json of an older format version, a newer one is refused", "[unit]") {
  // results/walk_fast's best.json (format version 1): its gait's Ds is 0.1243536327902078
  const std::string old = std::string(GS_TEST_DATA_DIR) + "/formats/best_v1_walk.json";
  const auto config = gs::agent::runtime::walk_objective_config({"Ts"}, {{"gait", old}});
  CHECK(config.base.step_length == 0.1243536327902078);
  const std::string newer = std::filesystem::temp_directory_path() / ("gs-best-newer-" + std::to_string(::getpid()) + ".json");
  std::ofstream(newer) << R"({"format": {"name": "gaitswarm.best", "version": 4}, "position": [], "gait": {}})";
  CHECK_THROWS_WITH(gs::agent::runtime::walk_objective_config({"Ts"}, {{"gait", newer}}),
                    Catch::Contains(newer + ": gaitswarm.best version 4 is newer"));
  std::filesystem::remove(newer);
}
