#include "sim_server/physics/world.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace gs::sim::physics;

namespace {
const SeenObject* find(const VisionSense& v, const std::string& name) {
  for (const auto& o : v.objects)
    if (o.name == name) return &o;
  return nullptr;
}

// the first See after `n` steps
VisionSense next_see(World& w, RobotId id) {
  for (int i = 0; i < 3; ++i) {
    w.step();
    if (w.perception(id).vision) return *w.perception(id).vision;
  }
  FAIL("no See within 3 cycles");
  return {};
}
}  // namespace

TEST_CASE("vision reports flags, goal posts and the ball in polar coordinates from the camera", "[unit][vision]") {
  const auto model = make_sim_model();
  WorldOptions o;
  o.ground_truth_ball = true;
  World w(model, o);
  const RobotId id = w.add_robot(0, Team::left, 1);
  w.reset_robot(id, -5.0, 0.0, 0.0);
  w.set_ball_position({-3.0, 1.0, model.ball.radius});
  const VisionSense v = next_see(w, id);
  const Eigen::Vector3d cam = w.camera_position(id);

  // ground truth
  REQUIRE(v.my_pos.has_value());
  CHECK(v.my_pos->isApprox(cam));
  CHECK(cam.z() == Approx(0.54).margin(0.003));
  CHECK(*v.my_orien == Approx(0.0).margin(1e-3));
  CHECK(v.ball_pos->x() == Approx(-3.0).margin(1e-3));

  // the ball, ahead and to the left, below the camera (head upright, facing +x)
  const SeenObject* b = find(v, "B");
  REQUIRE(b != nullptr);
  const Eigen::Vector3d rel = Eigen::Vector3d(-3.0, 1.0, model.ball.radius) - cam;
  CHECK(b->pos.dist == Approx(rel.norm()).margin(1e-3));
  CHECK(b->pos.theta == Approx(std::atan2(rel.y(), rel.x())).margin(2e-3));
  CHECK(b->pos.phi == Approx(std::atan2(rel.z(), std::hypot(rel.x(), rel.y()))).margin(2e-3));
  // the right goal's posts and flags are in view, the left ones behind the camera are not
  CHECK(find(v, "G1R") != nullptr);
  CHECK(find(v, "G2R") != nullptr);
  CHECK(find(v, "F1L") == nullptr);
  CHECK(find(v, "G1L") == nullptr);
  const SeenObject* g = find(v, "G1R");
  CHECK(g->pos.theta > 0.0);  // +y is to the robot's left
  // every line end lies inside the 120-degree cone
  REQUIRE_FALSE(v.lines.empty());
  for (const auto& l : v.lines)
    for (const Polar& p : {l.begin, l.end}) {
      CHECK(std::abs(p.theta) <= std::numbers::pi / 3.0 + 1e-6);
      CHECK(std::abs(p.phi) <= std::numbers::pi / 3.0 + 1e-6);
    }
}

TEST_CASE("vision sees other robots' parts and only every third cycle", "[unit][vision]") {
  const auto model = make_sim_model();
  World w(model);
  const RobotId a = w.add_robot(0, Team::left, 1);
  const RobotId b = w.add_robot(0, Team::right, 9);
  w.reset_robot(a, -5.0, 0.0, 0.0);
  w.reset_robot(b, -3.0, 0.0, std::numbers::pi);
  int sees = 0;
  for (int i = 0; i < 9; ++i) {
    w.step();
    if (w.perception(a).vision) ++sees;
  }
  CHECK(sees == 3);
  const VisionSense v = next_see(w, a);
  REQUIRE(v.players.size() == 2);
  // itself first (robot order): its lower arms, as the real server lists them (its head is the
  // camera; its feet are below the cone when it looks ahead)
  CHECK(v.players[0].team == Team::left);
  CHECK(v.players[0].unum == 1);
  REQUIRE(v.players[0].parts.size() == 2);
  CHECK(v.players[0].parts[0].name == "rlowerarm");
  CHECK(v.players[0].parts[1].name == "llowerarm");
  // walk_forward_rcss073.jsonl, standing in the zero pose: (rlowerarm (pol 0.18 -33.72 -22.43))
  // (llowerarm (pol 0.19 35.59 -21.82)), with the real server's noise (5 mm calibration error)
  for (const auto& part : v.players[0].parts) {
    CHECK(part.pos.dist == Approx(0.185).margin(0.01));
    CHECK(std::abs(part.pos.theta) * 180.0 / std::numbers::pi == Approx(34.7).margin(1.5));
    CHECK(part.pos.phi * 180.0 / std::numbers::pi == Approx(-22.1).margin(1.5));
  }
  CHECK(v.players[1].team == Team::right);
  CHECK(v.players[1].unum == 9);
  CHECK(v.players[1].parts.size() == 5);
  // the right team's ground truth is in its own (turned) coordinates
  const VisionSense vb = *w.perception(b).vision;
  CHECK(vb.my_pos->x() == Approx(3.0).margin(0.01));
  CHECK(*vb.my_orien == Approx(0.0).margin(0.01));
}

TEST_CASE("vision noise is off by default and seeded when on", "[unit][vision]") {
  const auto model = make_sim_model();
  auto dist_of_flag = [&](bool noise, std::uint64_t seed) {
    WorldOptions o;
    o.vision_noise = noise;
    o.seed = seed;
    World w(model, o);
    const RobotId id = w.add_robot(0, Team::left, 1);
    w.reset_robot(id, -5.0, 0.0, 0.0);
    const VisionSense v = next_see(w, id);
    return find(v, "F1R")->pos.dist;
  };
  const double exact = (Eigen::Vector3d(15.0, 10.0, 0.0) - Eigen::Vector3d(-5.0, 0.0, 0.54)).norm();
  CHECK(dist_of_flag(false, 1) == Approx(exact).margin(0.01));
  CHECK(dist_of_flag(true, 3) == dist_of_flag(true, 3));
  CHECK(dist_of_flag(true, 3) != dist_of_flag(true, 4));
  CHECK(dist_of_flag(true, 3) == Approx(exact).margin(0.1));
}

TEST_CASE("a new robot's first See matches the real server's (agent_nao.txt)", "[unit][vision]") {
  // recorded: the robot just created at (0, -1, 1.5), two steps into its fall, facing +y; its
  // first See is in that perception (the agent's first), not in the one before
  const auto model = make_sim_model();
  World w(model);
  const RobotId id = w.add_robot(0, Team::left, 1);
  w.step();
  CHECK_FALSE(w.perception(id).vision.has_value());
  w.step();
  REQUIRE(w.perception(id).vision.has_value());
  const VisionSense& v = *w.perception(id).vision;
  constexpr double d2r = std::numbers::pi / 180.0;
  struct Rec {
    const char* name;
    double dist, theta_deg, phi_deg;
  };
  // the real server adds noise (0.1 % of the distance, 0.15 deg, 5 mm calibration error)
  for (const Rec& r : {Rec{"F1L", 18.69, 53.54, -4.96}, Rec{"F1R", 18.69, -53.62, -5.14}, Rec{"B", 1.89, -0.10, -58.13}}) {
    INFO(r.name);
    const SeenObject* s = find(v, r.name);
    REQUIRE(s != nullptr);
    CHECK(s->pos.dist == Approx(r.dist).margin(0.005 + 0.003 * r.dist));
    CHECK(s->pos.theta == Approx(r.theta_deg * d2r).margin(0.6 * d2r));
    CHECK(s->pos.phi == Approx(r.phi_deg * d2r).margin(0.6 * d2r));
  }
  CHECK(v.objects.size() == 3);
  CHECK(v.lines.size() == 9);
  CHECK(v.my_pos->z() == Approx(1.64).margin(0.005));
  CHECK(*v.my_orien == Approx(90.0 * d2r).margin(1e-6));
  // the halfway line, clipped at the bottom of the view cone: (1.90 0.06 -59.75) (11.11 -0.11 -8.44)
  bool halfway = false;
  for (const auto& l : v.lines)
    if (std::abs(l.end.dist - 11.11) < 0.05 || std::abs(l.begin.dist - 11.11) < 0.05) {
      const Polar& near = l.begin.dist < l.end.dist ? l.begin : l.end;
      CHECK(near.dist == Approx(1.90).margin(0.03));
      CHECK(near.phi == Approx(-59.75 * d2r).margin(0.6 * d2r));
      halfway = true;
    }
  CHECK(halfway);
}

TEST_CASE("myorien is the camera's heading: it turns with the head yaw", "[unit][vision]") {
  // server-facts.md: hj1 turned to 34.38 deg, torso still, rcssserver3d read myorien 34.34 deg
  const auto model = make_sim_model();
  World w(model);
  const RobotId id = w.add_robot(0, Team::left, 1);
  w.reset_robot(id, -5.0, 0.0, 0.0);
  const int hj1 = w.robot_model(id).joint_index("hj1");
  for (int i = 0; i < 40 && w.joint_angle(id, hj1) < 0.6; ++i) {
    w.set_effector(id, "he1", 1.0);
    w.step();
  }
  w.set_effector(id, "he1", 0.0);
  const VisionSense v = next_see(w, id);
  const double yaw = w.joint_angle(id, hj1);
  const Eigen::Vector3d fwd = w.body_state(id, 0).rot * Eigen::Vector3d::UnitY();
  const double torso = std::atan2(fwd.y(), fwd.x());
  CHECK(yaw > 0.55);
  CHECK(std::abs(torso) < 0.01);
  CHECK(*v.my_orien == Approx(torso + yaw).margin(1e-3));
  // the right team's heading is turned by 180 degrees, head yaw included
  const RobotId r = w.add_robot(0, Team::right, 2);
  w.reset_robot(r, 5.0, 0.0, std::numbers::pi);
  const VisionSense vr = next_see(w, r);
  CHECK(*vr.my_orien == Approx(0.0).margin(0.01));
}
