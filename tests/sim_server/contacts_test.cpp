#include "sim_server/physics/world.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace gs::sim::physics;

TEST_CASE("a dropped ball falls as g says until it touches", "[unit][contacts]") {
  const auto model = make_sim_model();
  World w(model);
  const double z0 = 1.0;
  w.set_ball_position({3.0, 2.0, z0});
  // closed form with the linear drag c: v(t) = -(g/k)(1 - exp(-k t)), k = c/m
  const double g = 9.81;
  const double k = model.ball.linear_drag / model.ball.mass;
  double z = z0;
  int n = 0;
  while (true) {
    w.step();
    ++n;
    const double t = n * model.world.step;
    z = w.ball_state().pos.z();
    if (z < model.ball.radius + 0.05) break;
    const double z_exact = z0 - (g / k) * (t - (1.0 - std::exp(-k * t)) / k);
    INFO("t = " << t);
    // ODE's semi-implicit Euler step (velocity first, drag from the old velocity) is off the
    // closed form by about g dt t / 2 in height and k g dt t / 2 in speed
    CHECK(z == Approx(z_exact).margin(1.1 * g * model.world.step * t / 2.0 + 1e-6));
    CHECK(w.ball_state().vel.z() == Approx(-(g / k) * (1.0 - std::exp(-k * t))).margin(1.1 * k * g * model.world.step * t / 2.0 + 1e-6));
  }
  CHECK(n * model.world.step == Approx(std::sqrt(2.0 * (z0 - 0.09) / g)).margin(0.06));
  // it bounces (0.8 above 0.8 m/s) and comes to rest on the ground
  for (int i = 0; i < 300; ++i) w.step();
  CHECK(w.ball_state().pos.z() == Approx(model.ball.radius).margin(0.003));
  CHECK(w.ball_state().pos.x() == Approx(3.0).margin(1e-6));
}

TEST_CASE("robots with collisions off pass through each other and still stand on the field", "[unit][contacts]") {
  const auto model = make_sim_model();
  for (bool collide : {false, true}) {
    WorldOptions o;
    o.robot_collisions = collide;
    World w(model, o);
    const RobotId a = w.add_robot(0, Team::left, 1);
    const RobotId b = w.add_robot(0, Team::right, 1);
    w.reset_robot(a, -2.0, 0.0, 0.0);
    w.reset_robot(b, -2.0, 0.03, 0.0);  // nearly the same spot
    for (int i = 0; i < 100; ++i) w.step();
    const auto pa = w.body_state(a, 0).pos;
    const auto pb = w.body_state(b, 0).pos;
    INFO("collisions " << collide);
    if (!collide) {
      // both stand where they were put, overlapping
      CHECK(pa.z() == Approx(0.385).margin(0.005));
      CHECK(pb.z() == Approx(0.385).margin(0.005));
      CHECK(pa.y() == Approx(0.0).margin(0.002));
      CHECK(pb.y() == Approx(0.03).margin(0.002));
      CHECK(w.perception(a).frp.size() == 2);
    } else {
      // overlapping robots push each other apart
      CHECK((pa - pb).norm() > 0.06);
    }
  }
}

TEST_CASE("the goals are obstacles", "[unit][contacts]") {
  const auto model = make_sim_model();
  World w(model);
  // a ball rolled at the right goal's post stops short of passing it
  w.set_ball_position({14.0, 1.07, model.ball.radius});
  w.set_ball_velocity({3.0, 0.0, 0.0});
  for (int i = 0; i < 100; ++i) w.step();
  CHECK(w.ball_state().pos.x() < 15.0);
}

TEST_CASE("a rolled ball rolls and slows down, its spin stays bounded", "[unit][contacts]") {
  // NOTE: the ball's angular drag is 0.00005 N m s (server-facts.md): with the robots' 0.01 the
  // explicit torque changes the spin by -10.9 times itself per step (I = 2/5 m r^2 = 1.8e-5 kg m^2)
  // and the ball blows up within a few cycles
  const auto model = make_sim_model();
  World w(model);
  w.set_ball_position({0.0, 3.0, model.ball.radius});
  w.set_ball_velocity({1.5, 0.0, 0.0});
  double speed = 1.5;
  double max_spin = 0.0;
  for (int i = 0; i < 100; ++i) {
    w.step();
    const auto b = w.ball_state();
    CHECK(b.pos.z() == Approx(model.ball.radius).margin(0.005));
    CHECK(b.vel.norm() <= speed + 1e-9);  // never speeds up
    speed = b.vel.norm();
    max_spin = std::max(max_spin, b.ang_vel.norm());
  }
  CHECK(w.stats().fault_resets == 0);
  CHECK(w.ball_state().pos.x() > 0.3);  // it rolled
  CHECK(speed < 1.5);                    // and slowed down
  CHECK(max_spin < 1.2 * 1.5 / model.ball.radius);  // at most about rolling without slip
}
