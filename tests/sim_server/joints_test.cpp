#include "sim_server/physics/world.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace gs::sim::physics;

namespace {
struct Standing {
  SimModel model = make_sim_model();
  World world{model};
  RobotId id = 0;
  Standing() {
    id = world.add_robot(0, Team::left, 1);
    world.reset_robot(id, -5.0, 0.0, 0.0);
  }
};
}  // namespace

TEST_CASE("a joint driven faster than its max speed moves at the max speed", "[unit][joints]") {
  Standing s;
  const auto& t = s.world.robot_model(s.id);
  const int he1 = t.joint_index("he1");
  const double vmax = t.joints[static_cast<std::size_t>(he1)].max_speed;
  REQUIRE(vmax == Approx(6.1395).margin(1e-3));
  s.world.set_effector(s.id, "he1", 50.0);
  // the command acts one step later (the real server's pipeline), then persists
  s.world.step();
  CHECK(std::abs(s.world.joint_angle(s.id, he1)) < 1e-9);
  s.world.step();
  const double a1 = s.world.joint_angle(s.id, he1);
  for (int i = 0; i < 5; ++i) s.world.step();
  const double a6 = s.world.joint_angle(s.id, he1);
  // the motor is a soft ODE constraint (CFM): it reaches the target within a few 0.1 %
  CHECK(a1 == Approx(vmax * 0.02).epsilon(5e-3));
  CHECK((a6 - a1) / (5 * 0.02) == Approx(vmax).epsilon(5e-3));
  CHECK(s.world.joint_rate(s.id, he1) == Approx(vmax).epsilon(5e-3));
  // a velocity inside the max speed is followed as given, in the other direction too
  s.world.set_effector(s.id, he1, -1.5);
  for (int i = 0; i < 3; ++i) s.world.step();
  CHECK(s.world.joint_rate(s.id, he1) == Approx(-1.5).epsilon(5e-3));
}

TEST_CASE("a joint driven into its limit stops there", "[unit][joints]") {
  Standing s;
  const auto& t = s.world.robot_model(s.id);
  const int he2 = t.joint_index("hj2");
  const double hi = t.joints[static_cast<std::size_t>(he2)].max;
  s.world.set_effector(s.id, he2, 3.0);
  for (int i = 0; i < 50; ++i) s.world.step();  // 1 s at 3 rad/s would be 172 degrees
  const double a = s.world.joint_angle(s.id, he2);
  CHECK(a == Approx(hi).margin(0.01));
  for (int i = 0; i < 50; ++i) s.world.step();
  CHECK(s.world.joint_angle(s.id, he2) == Approx(a).margin(0.005));
}

TEST_CASE("an effector name that does not exist is refused", "[unit][joints]") {
  Standing s;
  CHECK_FALSE(s.world.set_effector(s.id, "lle7", 1.0));  // type 0 has no toes
  CHECK(s.world.set_effector(s.id, "lle6", 0.0));
  CHECK_THROWS_AS(s.world.set_effector(s.id, 22, 1.0), std::out_of_range);
}

TEST_CASE("a robot at rest falls asleep and a non-zero effector wakes it", "[unit][joints]") {
  Standing s;
  for (int i = 0; i < 100; ++i) s.world.step();
  CHECK_FALSE(s.world.robot_awake(s.id));
  // zero commands do not wake it (ODE auto-disable as the real server)
  s.world.set_effector(s.id, "he1", 0.0);
  s.world.step();
  s.world.step();
  CHECK_FALSE(s.world.robot_awake(s.id));
  // a moving command does, and the joint moves
  s.world.set_effector(s.id, "he1", 0.5);
  s.world.step();
  s.world.step();
  CHECK(s.world.robot_awake(s.id));
  CHECK(s.world.joint_angle(s.id, 0) == Approx(0.5 * 0.02).epsilon(0.01));
  // its feet still report the weight while it sleeps (the last feedback is kept)
  const double weight = s.model.robots.type(0).total_mass * 9.81;
  double fz = 0.0;
  for (const auto& f : s.world.perception(s.id).frp) fz += f.force.z();
  CHECK(fz == Approx(weight).epsilon(0.02));
}

TEST_CASE("an asleep robot keeps reporting the same perception, and a ball falling on it wakes it", "[unit][joints]") {
  // robot collisions off: the robot has an ODE world of its own, the ball comes to it
  SimModel model = make_sim_model();
  WorldOptions o;
  o.robot_collisions = false;
  World w(model, o);
  const RobotId id = w.add_robot(0, Team::left, 1);
  w.reset_robot(id, -5.0, 0.0, 0.0);
  for (int i = 0; i < 100; ++i) w.step();
  REQUIRE_FALSE(w.robot_awake(id));
  const Perception first = w.perception(id);
  const double weight = model.robots.type(0).total_mass * 9.81;
  REQUIRE(first.frp.size() == 2);
  CHECK(first.frp[0].force.z() + first.frp[1].force.z() == Approx(weight).epsilon(0.02));
  for (int i = 0; i < 20; ++i) {
    w.step();
    const Perception& p = w.perception(id);
    REQUIRE(p.frp.size() == 2);
    for (std::size_t f = 0; f < 2; ++f) {
      CHECK(p.frp[f].force == first.frp[f].force);
      CHECK(p.frp[f].centre == first.frp[f].centre);
    }
    CHECK(p.joint_angles == first.joint_angles);
    CHECK(p.gyro == first.gyro);
  }
  CHECK_FALSE(w.robot_awake(id));

  // a ball dropped 0.2 m above the head hits it and bounces up
  const Eigen::Vector3d head = w.camera_position(id);
  w.set_ball_position(head + Eigen::Vector3d(0.0, 0.0, 0.2));
  double up = 0.0;
  bool woke = false;
  for (int i = 0; i < 25; ++i) {
    w.step();
    woke = woke || w.robot_awake(id);
    const BodyState b = w.ball_state();
    if (b.pos.z() > head.z()) up = std::max(up, b.vel.z());
  }
  CHECK(woke);
  CHECK(w.stats().ball_moves >= 1);
  CHECK(up > 0.3);  // it bounced off the head instead of falling through
}
