#include "sim_server/physics/sim_model.hpp"

#include <catch2/catch.hpp>

using gs::sim::physics::make_sim_model;
using gs::sim::physics::mix_surfaces;

TEST_CASE("contact surfaces mix to the real server's effective values", "[unit][model]") {
  const auto m = make_sim_model();
  SECTION("NAO on the ground: soft ERP 0.4, soft CFM 1e-4, slip 5e-3, no bounce") {
    const auto s = mix_surfaces(m.robot_side("nao_default"), m.field.ground);
    CHECK(s.soft_erp == Approx(0.4).epsilon(1e-6));
    CHECK(s.soft_cfm == Approx(1e-4).epsilon(1e-6));
    CHECK(s.slip == Approx(5e-3).epsilon(1e-6));
    CHECK_FALSE(s.bounce_mode);
    const auto f = mix_surfaces(m.robot_side("nao_touchperceptor"), m.field.ground);
    CHECK(f.soft_erp == Approx(0.4).epsilon(1e-6));
  }
  SECTION("ball on the ground: soft ERP 0.35, soft CFM 0.05, slip 0.3025, bounce 0.8 above 0.8 m/s") {
    const auto s = mix_surfaces(m.ball.surface, m.field.ground);
    CHECK(s.soft_erp == Approx(0.35).epsilon(1e-6));
    CHECK(s.soft_cfm == Approx(0.05).epsilon(1e-6));
    CHECK(s.slip == Approx(0.3025).epsilon(1e-6));
    REQUIRE(s.bounce_mode);
    CHECK(s.bounce == Approx(0.8).epsilon(1e-6));
    CHECK(s.bounce_vel == Approx(0.8).epsilon(1e-6));
  }
  SECTION("mixing is symmetric") {
    const auto a = mix_surfaces(m.ball.surface, m.robot_side("nao_default"));
    const auto b = mix_surfaces(m.robot_side("nao_default"), m.ball.surface);
    CHECK(a.soft_erp == b.soft_erp);
    CHECK(a.slip == b.slip);
    CHECK(a.soft_cfm == b.soft_cfm);
  }
}

TEST_CASE("the field has the real server's size, goals, flags and lines", "[unit][model]") {
  const auto m = make_sim_model();
  CHECK(m.field.length == 30.0);
  CHECK(m.field.width == 20.0);
  CHECK(m.field.goal_boxes.size() == 8);
  CHECK(m.field.landmarks.size() == 8);
  CHECK(m.field.lines.size() == 21);
  for (const auto& l : m.field.landmarks) {
    INFO(l.name);
    CHECK(std::abs(l.pos.x()) == Approx(15.0));
    if (l.name[0] == 'G') CHECK(std::abs(l.pos.y()) == Approx(1.05));
    if (l.name[0] == 'F') CHECK(std::abs(l.pos.y()) == Approx(10.0));
  }
  CHECK(m.world.step == 0.02);
  CHECK(m.world.max_contacts == 4);
  CHECK(m.ball.mass == 0.026);
  CHECK(m.ball.radius == 0.042);
}

TEST_CASE("a model with a bad joint speed is rejected naming the joint", "[unit][model]") {
  auto robots = gs::model::nao_models();
  robots.types[0].joints[3].max_speed = 0.0;
  CHECK_THROWS_WITH(make_sim_model(robots), Catch::Contains(robots.types[0].joints[3].perceptor) && Catch::Contains("max speed"));
  CHECK_THROWS_WITH(make_sim_model().robot_side("nope"), Catch::Contains("nope"));
}
