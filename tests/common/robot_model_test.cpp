#include "common/robot_model.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using gs::model::nao_models;

TEST_CASE("every robot type's body masses add up to the recorded total mass", "[unit][model]") {
  const auto& models = nao_models();
  REQUIRE(models.types.size() == 5);
  for (const auto& t : models.types) {
    double mass = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (const auto& b : t.bodies) {
      mass += b.mass;
      moment += b.mass * b.pos;
    }
    INFO("type " << t.id);
    CHECK(mass == Approx(t.total_mass).margin(1e-6));
    CHECK(mass == Approx(4.607).margin(1e-3));
    // the CoM the data records is the mass-weighted mean of the body centres
    const Eigen::Vector3d com = moment / mass;
    CHECK((com - t.com_zero_pose).norm() < 1e-6);
  }
}

TEST_CASE("the NAO has 22 hinges (24 with toes) with limits in radians", "[unit][model]") {
  const auto& models = nao_models();
  CHECK(models.type(0).joints.size() == 22);
  CHECK(models.type(4).joints.size() == 24);
  const auto& t0 = models.type(0);
  const auto& knee = t0.joints.at(static_cast<std::size_t>(t0.joint_index("llj4")));
  CHECK(knee.effector == "lle4");
  CHECK(knee.min == Approx(-130.0 * std::numbers::pi / 180.0));
  CHECK(knee.max == Approx(1.0 * std::numbers::pi / 180.0));
  CHECK(knee.axis.norm() == Approx(1.0));
  const auto& yawpitch = t0.joints.at(static_cast<std::size_t>(t0.joint_index("lle1")));
  CHECK(yawpitch.axis.norm() == Approx(1.0).margin(1e-12));
  CHECK(t0.bodies.at(static_cast<std::size_t>(knee.child_body)).name == "lshank");
  CHECK(t0.joint_index("nope") == -1);
  CHECK_THROWS_WITH(models.type(5), Catch::Contains("robot type 5"));
}

TEST_CASE("a malformed model file is rejected naming the key", "[unit][model]") {
  CHECK_THROWS_WITH(gs::model::parse_robot_models("{"), Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(gs::model::parse_robot_models("{}"), Catch::Contains("joint_defaults"));
}
