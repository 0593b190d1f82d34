// Say and hear: the direction a voice comes from, worked out by hand, and the timing of the real
// server (PROTOCOL.md: said in reply to perception k, heard in perception k + 2; the speaker
// hears itself as `self`, HearPerceptor).
#include "sim_server/game/say.hpp"

#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "sim_server/physics/sim_model.hpp"

using namespace gs::sim::physics;
namespace game = gs::sim::game;
using game::hear_direction;
using game::Radio;
constexpr double pi = std::numbers::pi;

namespace {
// a torso turned to face `heading` (rad, world, 0 = +x): the model's forward axis is +y
Eigen::Matrix3d facing(double heading) {
  return Eigen::AngleAxisd(heading - pi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
}  // namespace

TEST_CASE("a voice's direction is its bearing from the listener's heading, left positive", "[unit][game]") {
  const Eigen::Vector3d o(1.0, 2.0, 0.5);
  // facing +x
  CHECK(hear_direction(o, facing(0.0), o + Eigen::Vector3d(5.0, 0.0, 0.0)) == Approx(0.0).margin(1e-12));
  CHECK(hear_direction(o, facing(0.0), o + Eigen::Vector3d(0.0, 5.0, 0.0)) == Approx(pi / 2.0));
  CHECK(hear_direction(o, facing(0.0), o + Eigen::Vector3d(0.0, -5.0, 0.0)) == Approx(-pi / 2.0));
  CHECK(std::abs(hear_direction(o, facing(0.0), o + Eigen::Vector3d(-5.0, 0.0, 0.0))) == Approx(pi));
  CHECK(hear_direction(o, facing(0.0), o + Eigen::Vector3d(3.0, 3.0, 0.0)) == Approx(pi / 4.0));
  // the height does not count
  CHECK(hear_direction(o, facing(0.0), o + Eigen::Vector3d(5.0, 0.0, 3.0)) == Approx(0.0).margin(1e-12));
  // facing +y (the identity: the model's forward axis) a voice at +x comes from the right
  CHECK(hear_direction(o, Eigen::Matrix3d::Identity(), o + Eigen::Vector3d(5.0, 0.0, 0.0)) == Approx(-pi / 2.0));
  // facing 170 degrees, a voice at -170 degrees is 20 degrees to the left, not 340 to the right
  const double d = 10.0 * pi / 180.0;
  const Eigen::Vector3d at(std::cos(pi + d) * 4.0, std::sin(pi + d) * 4.0, 0.0);
  CHECK(hear_direction(Eigen::Vector3d::Zero(), facing(pi - d), at) == Approx(2.0 * d));
}

TEST_CASE("what is said before a cycle is heard after the next one, by the speaker as self", "[unit][game]") {
  const SimModel model = make_sim_model();
  World w(model);
  const RobotId a = w.add_robot(0, Team::left, 1);
  const RobotId b = w.add_robot(0, Team::right, 1);
  w.reset_robot(a, -2.0, 0.0, 0.0);  // faces b, which is straight ahead
  w.reset_robot(b, 2.0, 0.0, pi);
  Radio radio;
  std::vector<gs::proto::Hear> ha, hb;

  // said in reply to perception k
  radio.say(a, "Alpha", "hi");
  radio.say(b, "Beta", "yo");
  // perception k + 1: nothing yet
  radio.next_cycle();
  radio.hears(w, a, 1.0, ha);
  radio.hears(w, b, 1.0, hb);
  CHECK(ha.empty());
  CHECK(hb.empty());
  // perception k + 2: both messages, in the order said
  radio.next_cycle();
  radio.hears(w, a, 1.5, ha);
  radio.hears(w, b, 1.5, hb);
  REQUIRE(ha.size() == 2);
  REQUIRE(hb.size() == 2);
  CHECK(ha[0].self);
  CHECK(ha[0].team == "Alpha");
  CHECK(ha[0].message == "hi");
  CHECK(ha[0].time == 1.5);
  CHECK_FALSE(ha[1].self);
  CHECK(ha[1].team == "Beta");
  CHECK(ha[1].message == "yo");
  CHECK(ha[1].direction == Approx(0.0).margin(1e-6));  // b is straight ahead of a
  CHECK_FALSE(hb[0].self);
  CHECK(hb[0].message == "hi");
  CHECK(hb[0].direction == Approx(0.0).margin(1e-6));  // and a straight ahead of b
  CHECK(hb[1].self);
  // perception k + 3: heard once only
  radio.next_cycle();
  ha.clear();
  radio.hears(w, a, 1.52, ha);
  CHECK(ha.empty());
}

TEST_CASE("a speaker that left is not heard", "[unit][game]") {
  const SimModel model = make_sim_model();
  World w(model);
  const RobotId a = w.add_robot(0, Team::left, 1);
  const RobotId b = w.add_robot(0, Team::left, 2);
  Radio radio;
  radio.say(b, "Alpha", "bye");
  radio.next_cycle();
  w.remove_robot(b);
  radio.next_cycle();
  std::vector<gs::proto::Hear> ha;
  radio.hears(w, a, 0.0, ha);
  CHECK(ha.empty());
}
