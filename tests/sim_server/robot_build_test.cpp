#include "sim_server/physics/world.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace gs::sim::physics;

TEST_CASE("every robot type's ODE bodies carry the data's mass and centre of mass", "[unit][build]") {
  const auto model = make_sim_model();
  World w(model);
  for (const auto& t : model.robots.types) {
    INFO("type " << t.id);
    const RobotId id = w.add_robot(t.id, Team::left, t.id + 1);
    CHECK(w.robot_model(id).joints.size() == (t.use_toe ? 24u : 22u));
    // standing with straight legs: the sole is on the ground, all joints at zero
    w.reset_robot(id, -3.0, -4.0 + 2.0 * t.id, 0.0);
    CHECK(w.robot_mass(id) == Approx(4.607).margin(1e-3));
    CHECK(w.robot_mass(id) == Approx(t.total_mass).margin(1e-9));
    // CoM height above the sole from the ODE bodies, against the data's CoM (torso frame) and
    // torso height (type 0: 0.306 m)
    const double com_above_sole = w.robot_com(id).z();
    CHECK(com_above_sole == Approx(t.torso_height_standing + t.com_zero_pose.z()).margin(1e-9));
    if (t.id == 0) CHECK(com_above_sole == Approx(0.306).margin(0.001));
    // the model's forward (+y) is the heading: CoM sits ahead of the torso centre along +x
    CHECK(w.robot_com(id).x() - w.body_state(id, 0).pos.x() == Approx(t.com_zero_pose.y()).margin(1e-9));
  }
}

TEST_CASE("hinges measure the child's rotation about the model axis", "[unit][build]") {
  const auto model = make_sim_model();
  World w(model);
  const RobotId id = w.add_robot(0, Team::left, 1);
  w.reset_robot(id, 0.0, 0.0, std::numbers::pi / 2.0);  // model frame = world frame
  const auto& t = w.robot_model(id);
  const int hip = t.joint_index("llj3");
  const int foot = t.body_index("lfoot");
  auto foot_in_torso = [&] {
    const BodyState t0 = w.body_state(id, 0);
    return Eigen::Vector3d(t0.rot.transpose() * (w.body_state(id, foot).pos - t0.pos));
  };
  const Eigen::Vector3d f0 = foot_in_torso();
  // lj3 > 0 swings the thigh (and the foot) forward, to model +y
  w.set_effector(id, hip, 2.0);
  for (int i = 0; i < 6; ++i) w.step();
  CHECK(w.joint_angle(id, hip) > 0.1);
  CHECK(foot_in_torso().y() > f0.y() + 0.02);
}

TEST_CASE("robots are added and removed at any time", "[unit][build]") {
  const auto model = make_sim_model();
  World w(model);
  const RobotId a = w.add_robot(0, Team::left, 1);
  const RobotId b = w.add_robot(2, Team::right, 7);
  w.step();
  const RobotId c = w.add_robot(4, Team::left, 3);
  w.remove_robot(b);
  w.step();
  CHECK(w.robots() == std::vector<RobotId>{a, c});
  CHECK_FALSE(w.has_robot(b));
  CHECK(w.robot_team(c) == Team::left);
  CHECK(w.robot_unum(c) == 3);
  CHECK(w.robot_type(c) == 4);
  w.set_robot_identity(c, Team::right, 11);  // init after scene
  CHECK(w.robot_team(c) == Team::right);
  CHECK(w.robot_unum(c) == 11);
  CHECK_THROWS_AS(w.set_robot_identity(b, Team::left, 1), std::out_of_range);
  CHECK_THROWS_AS(w.remove_robot(b), std::out_of_range);
  CHECK_THROWS_AS(w.add_robot(5, Team::left, 1), std::out_of_range);
  CHECK_THROWS_AS(w.perception(b), std::out_of_range);
}

TEST_CASE("bad world options are rejected naming the option", "[unit][build]") {
  const auto model = make_sim_model();
  WorldOptions o;
  o.threads = 0;
  CHECK_THROWS_WITH(World(model, o), Catch::Contains("threads"));
}
