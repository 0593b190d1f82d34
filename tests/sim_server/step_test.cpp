#include "sim_server/physics/world.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

using namespace gs::sim::physics;

TEST_CASE("a robot beamed standing stays standing for 10 s with the right sensor readings", "[unit][step]") {
  const auto model = make_sim_model();
  World w(model);
  const RobotId id = w.add_robot(0, Team::left, 1);
  w.beam(id, -5.0, 0.0, 0.0);
  w.step();
  w.step();
  // the beam put the torso upright at the beam height, facing +x
  CHECK(w.body_state(id, 0).pos.x() == Approx(-5.0).margin(1e-9));
  const double weight = model.robots.type(0).total_mass * 9.81;
  double z_min = 1.0, z_max = 0.0;
  for (int i = 0; i < 500; ++i) {
    w.step();
    if (i < 50) continue;  // the 1.5 cm drop of the beam settles
    const double z = w.body_state(id, 0).pos.z();
    z_min = std::min(z_min, z);
    z_max = std::max(z_max, z);
    const Perception& p = w.perception(id);
    REQUIRE(p.frp.size() == 2);
    INFO("cycle " << i);
    CHECK(p.frp[0].force.z() + p.frp[1].force.z() == Approx(weight).epsilon(0.02));
    CHECK(p.acc.z() == Approx(9.81).margin(0.1));
    CHECK(p.gyro.norm() < 0.01);
  }
  CHECK(z_max - z_min < 0.003);
  // the feet's force-weighted centre is the CoM's ground projection: in the foot frame it sits
  // (CoM - foot centre) along the model's forward axis, on the sole
  const auto& t = model.robots.type(0);
  const double foot_y = t.bodies[static_cast<std::size_t>(t.body_index("lfoot"))].pos.y();
  const Perception& p = w.perception(id);
  for (const auto& f : p.frp) {
    INFO(f.name);
    CHECK(f.centre.y() == Approx(t.com_zero_pose.y() - foot_y).margin(0.002));
    CHECK(f.centre.z() == Approx(-0.01).margin(0.001));
    CHECK(std::abs(f.centre.x()) < 0.002);
  }
  CHECK(z_min == Approx(0.385).margin(0.005));
  const Eigen::Vector3d fwd = w.body_state(id, 0).rot * Eigen::Vector3d::UnitY();
  CHECK(fwd.x() == Approx(1.0).margin(1e-3));
}

namespace {
// all body states of all robots and the ball, as raw bytes
std::vector<double> snapshot(const World& w) {
  std::vector<double> s;
  for (RobotId id : w.robots())
    for (int b = 0; b < static_cast<int>(w.robot_model(id).bodies.size()); ++b) {
      const BodyState st = w.body_state(id, b);
      s.insert(s.end(), st.pos.data(), st.pos.data() + 3);
      s.insert(s.end(), st.vel.data(), st.vel.data() + 3);
      s.insert(s.end(), st.ang_vel.data(), st.ang_vel.data() + 3);
      s.insert(s.end(), st.rot.data(), st.rot.data() + 9);
    }
  const BodyState b = w.ball_state();
  s.insert(s.end(), b.pos.data(), b.pos.data() + 3);
  return s;
}

std::vector<double> run(std::uint64_t seed, int cycles) {
  const auto model = make_sim_model();
  WorldOptions o;
  o.seed = seed;
  o.vision_noise = true;
  World w(model, o);
  std::mt19937_64 rng(42);  // the command sequence
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<RobotId> ids = {w.add_robot(0, Team::left, 1), w.add_robot(4, Team::left, 2), w.add_robot(1, Team::right, 1)};
  // two robots close enough to meet, one apart, the ball dropped between the first two
  w.reset_robot(ids[0], -1.0, 0.0, 0.0);
  w.reset_robot(ids[1], -1.0, 0.35, 0.0);
  w.reset_robot(ids[2], -3.0, 0.0, std::numbers::pi);
  w.set_ball_position({-0.85, 0.17, 0.3});
  double seen = 0.0;
  for (int c = 0; c < cycles; ++c) {
    for (RobotId id : ids)
      for (int j = 0; j < static_cast<int>(w.robot_model(id).joints.size()); ++j) w.set_effector(id, j, u(rng));
    w.step();
    if (const auto& v = w.perception(ids[0]).vision)
      for (const auto& o2 : v->objects) seen += o2.pos.dist;
  }
  std::vector<double> s = snapshot(w);
  s.push_back(seen);
  return s;
}
}  // namespace

TEST_CASE("two runs with the same model, seed and commands are bit-identical", "[unit][step]") {
  const std::vector<double> a = run(7, 1000);
  const std::vector<double> b = run(7, 1000);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  // the vision noise depends on the seed
  CHECK(run(7, 30).back() != run(8, 30).back());
  CHECK(run(7, 30).back() == run(7, 30).back());
}

TEST_CASE("a NaN or exploding state resets that robot and is counted", "[unit][step]") {
  const auto model = make_sim_model();
  World w(model);
  const RobotId a = w.add_robot(0, Team::left, 1);
  const RobotId b = w.add_robot(0, Team::left, 2);
  w.reset_robot(a, -4.0, 1.0, 0.0);
  w.reset_robot(b, -4.0, -1.0, 0.0);
  for (int i = 0; i < 10; ++i) w.step();
  w.inject_torso_velocity(a, {std::nan(""), 0.0, 0.0});
  w.step();
  CHECK(w.stats().fault_resets == 1);
  CHECK(w.last_fault_resets() == std::vector<RobotId>{a});
  w.inject_torso_velocity(b, {0.0, 1e6, 0.0});
  w.step();
  CHECK(w.stats().fault_resets == 2);
  CHECK(w.last_fault_resets() == std::vector<RobotId>{b});
  w.step();
  CHECK(w.last_fault_resets().empty());
  for (int i = 0; i < 20; ++i) w.step();
  for (RobotId id : {a, b}) {
    const auto s = w.body_state(id, 0);
    CHECK(std::isfinite(s.pos.x()));
    CHECK(s.pos.x() == Approx(-4.0).margin(0.01));
    CHECK(s.pos.z() == Approx(0.385).margin(0.01));
  }
  CHECK(w.body_state(a, 0).pos.y() == Approx(1.0).margin(0.01));
}

TEST_CASE("beam works before kick-off only, in the team's own coordinates", "[unit][step]") {
  const auto model = make_sim_model();
  WorldOptions o;
  o.robot_collisions = false;  // both robots are created at the same point
  World w(model, o);
  const RobotId l = w.add_robot(0, Team::left, 1);
  const RobotId r = w.add_robot(0, Team::right, 1);
  w.beam(l, -3.0, 2.0, std::numbers::pi / 2.0);
  w.beam(r, -3.0, 2.0, 0.0);
  w.step();
  CHECK(w.body_state(l, 0).pos.z() < 1.5);  // still falling from the creation point
  CHECK(w.body_state(l, 0).pos.x() == Approx(0.0).margin(1e-9));
  w.step();
  const auto sl = w.body_state(l, 0);
  const auto sr = w.body_state(r, 0);
  CHECK(sl.pos.x() == Approx(-3.0).margin(1e-6));
  CHECK(sl.pos.y() == Approx(2.0).margin(1e-6));
  CHECK(sl.pos.z() == Approx(model.world.beam_height - 9.81 * 0.0004).margin(1e-4));  // one step of fall
  CHECK((sl.rot * Eigen::Vector3d::UnitY()).y() == Approx(1.0).margin(1e-6));  // pi/2: faces +y
  CHECK(sr.pos.x() == Approx(3.0).margin(1e-6));
  CHECK(sr.pos.y() == Approx(-2.0).margin(1e-6));
  CHECK((sr.rot * Eigen::Vector3d::UnitY()).x() == Approx(-1.0).margin(1e-6));  // faces the left goal
  // beaming onto the other half is clamped to the own half; with beams disabled (the game's
  // rule in PlayOn) it is ignored
  w.beam(l, 5.0, 0.0, 0.0);
  w.step();
  w.step();
  CHECK(w.body_state(l, 0).pos.x() == Approx(0.0).margin(1e-4));
  w.enable_beams(false);
  w.beam(l, -8.0, 0.0, 0.0);
  w.step();
  w.step();
  CHECK(w.body_state(l, 0).pos.x() == Approx(0.0).margin(0.05));
}

TEST_CASE("trainer move, set position and reset place the robot at once", "[unit][step]") {
  const auto model = make_sim_model();
  World w(model);
  const RobotId id = w.add_robot(0, Team::left, 1);
  w.reset_robot(id, 0.0, 0.0, 0.0);
  const int knee = w.robot_model(id).joint_index("llj4");
  w.set_effector(id, knee, -2.0);
  for (int i = 0; i < 20; ++i) w.step();
  const double bent = w.joint_angle(id, knee);
  REQUIRE(bent < -0.3);
  // move: ROT 0 faces +y, -90 degrees faces +x; joints kept
  w.move_robot(id, {2.0, 3.0, 0.6}, -std::numbers::pi / 2.0);
  auto s = w.body_state(id, 0);
  CHECK(s.pos.isApprox(Eigen::Vector3d(2.0, 3.0, 0.6)));
  CHECK((s.rot * Eigen::Vector3d::UnitY()).x() == Approx(1.0).margin(1e-9));
  CHECK(w.joint_angle(id, knee) == Approx(bent).margin(1e-9));
  CHECK(s.vel.norm() == 0.0);
  // set position: orientation kept
  w.set_robot_position(id, {-1.0, -1.0, 0.7});
  s = w.body_state(id, 0);
  CHECK(s.pos.isApprox(Eigen::Vector3d(-1.0, -1.0, 0.7)));
  CHECK((s.rot * Eigen::Vector3d::UnitY()).x() == Approx(1.0).margin(1e-9));
  // reset: standing, all joints at zero angle and rate, bodies at rest
  w.reset_robot(id, 1.0, 1.0, std::numbers::pi);
  for (int j = 0; j < 22; ++j) {
    CHECK(w.joint_angle(id, j) == Approx(0.0).margin(1e-9));
    CHECK(w.joint_rate(id, j) == Approx(0.0).margin(1e-9));
  }
  for (int b = 0; b < 23; ++b) CHECK(w.body_state(id, b).vel.norm() == 0.0);
  CHECK(w.body_state(id, 0).pos.z() == Approx(0.385).margin(1e-9));
  for (int i = 0; i < 50; ++i) w.step();
  CHECK(w.body_state(id, 0).pos.z() == Approx(0.385).margin(0.003));
  CHECK(w.joint_angle(id, knee) == Approx(0.0).margin(0.001));  // the old command was dropped
}

TEST_CASE("the simulation time advances by one step a cycle", "[unit][step]") {
  const auto model = make_sim_model();
  World w(model);
  w.step();
  CHECK(w.time() == Approx(0.02));
  for (int i = 0; i < 10; ++i) w.step();
  CHECK(w.time() == Approx(0.22));
}

namespace {
// every body's state of every robot and the ball, and the perceptions, as raw doubles, after
// `cycles` cycles of a different joint drive per robot
struct Scene {
  int threads = 1;
  int ode_threads = 1;
  bool collisions = false;
  double spacing = 1.5;     ///< m between robots (0.25: they fall onto each other)
  bool ball_among = false;  ///< the ball lies at the first robot's feet
  int cycles = 300;
};

std::vector<double> run_scene(const Scene& sc, WorldStats* stats = nullptr) {
  const auto model = make_sim_model();
  WorldOptions o;
  o.threads = sc.threads;
  o.ode_threads = sc.ode_threads;
  o.robot_collisions = sc.collisions;
  World w(model, o);
  std::vector<RobotId> ids;
  for (int i = 0; i < 6; ++i) {
    ids.push_back(w.add_robot(i % 5, Team::left, i + 1));
    w.reset_robot(ids.back(), -6.0, sc.spacing * i, 0.3 * i);
  }
  if (sc.ball_among) w.set_ball_position(Eigen::Vector3d(-5.85, 0.0, model.ball.radius));
  const auto& t = model.robots.type(0);
  for (int c = 0; c < sc.cycles; ++c) {
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (int j = 0; j < static_cast<int>(t.joints.size()); ++j)
        w.set_effector(ids[i], j, 2.0 * std::sin(0.05 * c * static_cast<double>(i + 1) + 0.3 * j));
    w.step();
  }
  std::vector<double> s;
  auto put = [&](const BodyState& st) {
    s.insert(s.end(), st.pos.data(), st.pos.data() + 3);
    s.insert(s.end(), st.rot.data(), st.rot.data() + 9);
    s.insert(s.end(), st.vel.data(), st.vel.data() + 3);
    s.insert(s.end(), st.ang_vel.data(), st.ang_vel.data() + 3);
  };
  for (RobotId id : ids)
    for (int b = 0; b < static_cast<int>(w.robot_model(id).bodies.size()); ++b) put(w.body_state(id, b));
  put(w.ball_state());
  for (RobotId id : ids) {
    const Perception& p = w.perception(id);
    s.insert(s.end(), p.joint_angles.begin(), p.joint_angles.end());
    s.insert(s.end(), p.acc.data(), p.acc.data() + 3);
    for (const auto& f : p.frp) s.insert(s.end(), f.force.data(), f.force.data() + 3);
  }
  if (stats != nullptr) *stats = w.stats();
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
}  // namespace

TEST_CASE("robots stepped side by side on several threads give the states of one thread, bit for bit", "[unit][step]") {
  // robot collisions off: every robot is a partition of its own; with the ball at a robot's feet
  // it moves into that robot's partition
  for (const bool ball_among : {false, true}) {
    INFO((ball_among ? "ball among the robots" : "ball at the centre spot"));
    Scene sc;
    sc.ball_among = ball_among;
    WorldStats stats;
    const std::vector<double> one = run_scene(sc, &stats);
    REQUIRE(one.size() > 6 * 13 * 18);
    for (double v : one) REQUIRE(std::isfinite(v));
    if (ball_among) {
      CHECK(stats.ball_moves >= 1);
    } else {
      CHECK(stats.ball_moves == 0);
      CHECK(stats.fault_resets == 0);
    }
    for (const int threads : {2, 3}) {
      sc.threads = threads;
      INFO(threads << " threads");
      CHECK(same_bits(one, run_scene(sc)));
    }
  }
  // the scene is not trivial: one cycle less gives other states
  Scene shorter;
  shorter.cycles = 299;
  CHECK_FALSE(same_bits(run_scene(Scene{}), run_scene(shorter)));
}

TEST_CASE("with robot collisions the robots share one world, whatever the thread count", "[unit][step]") {
  Scene sc;
  sc.collisions = true;
  sc.spacing = 0.25;  // they fall onto each other
  const std::vector<double> one = run_scene(sc);
  sc.threads = 2;
  CHECK(same_bits(one, run_scene(sc)));
  // and they do touch: apart, the same drive ends elsewhere
  Scene apart = sc;
  apart.collisions = false;
  CHECK_FALSE(same_bits(one, run_scene(apart)));
}

TEST_CASE("ODE's threaded island stepping runs the shared world (not bit-reproducible)", "[unit][step]") {
  const auto model = make_sim_model();
  WorldOptions o;
  o.ode_threads = 2;
  World w(model, o);
  std::vector<RobotId> ids;
  for (int i = 0; i < 3; ++i) {
    ids.push_back(w.add_robot(0, Team::left, i + 1));
    w.reset_robot(ids.back(), -6.0, 2.0 * i, 0.0);
  }
  for (int c = 0; c < 100; ++c) {
    for (RobotId id : ids) w.set_effector(id, "lae1", std::sin(0.1 * c));
    w.step();
  }
  for (RobotId id : ids) CHECK(w.body_state(id, 0).pos.z() == Approx(0.385).margin(0.005));
  CHECK(w.stats().fault_resets == 0);
  // it needs the one shared world
  o.robot_collisions = false;
  CHECK_THROWS_WITH(World(model, o), Catch::Contains("ode_threads"));
}

TEST_CASE("the float32 clock reads as rcssserver3d's: the real server's `now` sequence, 0.03 step included",
          "[unit][step][clock]") {
  // the `now` that rcssserver3d 0.7.3 sent in its first 637 perceptions of a free-running
  // sync-mode session (tests/data/gaitswarm_fast_walk_rcss073.jsonl): 1366.57, then 0.02 a
  // step but one 0.03, from s2a message 214 to 215
  const auto model = make_sim_model();
  WorldOptions o;
  o.clock = ClockMode::float32;
  o.clock_origin = 1366.57;
  World w(model, o);
  const RobotId id = w.add_robot(0, Team::left, 1);
  auto printed = [](double t) {
    char s[32];
    std::snprintf(s, sizeof s, "%.2f", t);
    return std::string(s);
  };
  CHECK(printed(w.perception(id).time) == "1366.57");
  std::vector<std::string> now{printed(w.perception(id).time)};
  for (int i = 0; i < 636; ++i) {
    w.step();
    now.push_back(printed(w.perception(id).time));
    CHECK(w.time() == Approx(0.02 * (i + 1)).margin(1e-12));  // the physics' own time is exact
  }
  std::vector<std::size_t> odd;
  for (std::size_t i = 1; i < now.size(); ++i)
    if (std::abs(std::stod(now[i]) - std::stod(now[i - 1]) - 0.02) > 0.005) odd.push_back(i);
  REQUIRE(odd.size() == 1);
  CHECK(odd[0] == 215);
  CHECK(now[214] == "1370.85");  // as recorded
  CHECK(now[215] == "1370.88");
  CHECK(now.back() == "1379.30");

  // the exact clock from an origin: every step prints 0.02
  WorldOptions e;
  e.clock_origin = 1366.57;
  World x(model, e);
  const RobotId xid = x.add_robot(0, Team::left, 1);
  for (int i = 0; i < 636; ++i) x.step();
  CHECK(printed(x.perception(xid).time) == "1379.29");
  WorldOptions bad;
  bad.clock_origin = -1.0;
  CHECK_THROWS_WITH(World(model, bad), Catch::Contains("clock_origin"));
}
