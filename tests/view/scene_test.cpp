// The scene a viewer draws, from the real rcssserver3d's recorded monitor stream and from
// gaitswarm-sim's own monitor messages checked against its physics state.
#include "view/scene.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "sim_server/net/monitor_view.hpp"
#include "sim_server/physics/world.hpp"
#include "tests/proto/transcript.hpp"

using namespace gs;
using Catch::Matchers::WithinAbs;

namespace {

proto::MonitorMessage parsed(const std::string& text) {
  auto m = proto::parse_monitor_message(text);
  if (!m) FAIL("monitor message does not parse: " << m.error().message());
  return m.value();
}

const view::BodyPose* body(const view::RobotView& r, const std::string& name) {
  for (const auto& b : r.bodies)
    if (b.name == name) return &b;
  return nullptr;
}

// the angle between two unit quaternions, rad (q and -q are the same rotation)
double angle_between(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  double dot = 0.0;
  for (std::size_t i = 0; i < 4; ++i) dot += a[i] * b[i];
  return 2.0 * std::acos(std::min(1.0, std::abs(dot)));
}

}  // namespace

TEST_CASE("body_of_mesh names the model body of each NAO mesh", "[unit]") {
  int type = -1;
  CHECK(view::body_of_mesh("models/naobody3.obj", &type) == "torso");
  CHECK(type == 3);
  CHECK(view::body_of_mesh("models/naohead.obj") == "head");
  CHECK(view::body_of_mesh("models/lshank0.obj") == "lshank");
  CHECK(view::body_of_mesh("models/rupperarm0.obj") == "rupperarm");
  CHECK(view::body_of_mesh("models/rfoot.obj") == "rfoot");
  CHECK(view::body_of_mesh("models/lthigh.obj") == "lthigh");
  CHECK(view::body_of_mesh("models/soccerball.obj").empty());
  CHECK(view::body_of_mesh("models/naosoccerfield.obj").empty());
  CHECK(view::body_of_mesh("StdUnitBox").empty());
  CHECK(view::body_of_mesh("models/xthigh.obj").empty());
}

TEST_CASE("quaternion_of: rotations worked by hand", "[unit]") {
  // identity
  const proto::Transform id = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1};
  const auto q0 = view::quaternion_of(id);
  CHECK_THAT(q0[3], WithinAbs(1.0, 1e-12));
  // +90 degrees about z: x -> y, y -> -x; q = (0, 0, sin 45, cos 45)
  const proto::Transform rz = {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const auto q1 = view::quaternion_of(rz);
  CHECK(angle_between(q1, {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)}) < 1e-9);
  // 180 degrees about x: y -> -y, z -> -z; q = (1, 0, 0, 0)
  const proto::Transform rx = {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
  CHECK(angle_between(view::quaternion_of(rx), {1.0, 0.0, 0.0, 0.0}) < 1e-9);
}

TEST_CASE("the real server's monitor stream: one robot, its bodies, the ball and the field", "[unit]") {
  const auto messages = test::read_transcript("monitor.txt", "S2M");
  REQUIRE(messages.size() == 50);
  view::SceneTracker tracker;
  int need_full = 0;
  for (std::size_t i = 0; i < 4; ++i)
    need_full += tracker.feed(parsed(messages[i].message)) == view::FeedResult::need_full_state;
  CHECK(need_full == 0);

  // message 4 is the full state after (init): the numbers below are read off the recording by eye
  const view::SceneView& v = tracker.view();
  CHECK(v.field.length == 30.0);
  CHECK(v.field.width == 20.0);
  CHECK(v.field.goal_width == 2.1);
  CHECK(v.field.goal_depth == 0.6);
  CHECK(v.field.goal_height == 0.8);
  CHECK(v.field.ball_radius == 0.042);
  CHECK(v.play_mode == "BeforeKickOff");
  CHECK(v.team_left == "Probe");
  REQUIRE(v.ball.has_value());
  CHECK_THAT((*v.ball)[2], WithinAbs(0.0417605, 1e-9));
  REQUIRE(v.robots.size() == 1);
  const view::RobotView& r = v.robots[0];
  CHECK(r.side == "left");
  CHECK(r.team == "Probe");
  CHECK(r.unum == 1);
  CHECK(r.type == 0);
  // torso, head, both arms (upper and lower), both legs (thigh, shank, foot)
  CHECK(r.bodies.size() == 12);
  CHECK(r.bodies.front().name == "torso");
  for (const char* name : {"head", "rupperarm", "rlowerarm", "lupperarm", "llowerarm", "rthigh", "rshank", "rfoot",
                           "lthigh", "lshank", "lfoot"})
    CHECK(body(r, name) != nullptr);

  // the torso's body TRF: (-8, 1, 0.388232), turned -90 degrees about z (beamed facing +x); the
  // mesh's own alignment rotation below it is not the body's frame
  const view::BodyPose* torso = body(r, "torso");
  CHECK_THAT(torso->pos[0], WithinAbs(-8.0, 1e-9));
  CHECK_THAT(torso->pos[1], WithinAbs(1.0, 1e-9));
  CHECK_THAT(torso->pos[2], WithinAbs(0.388232, 1e-9));
  CHECK(angle_between(torso->quat, {0.0, 0.0, -std::sqrt(0.5), std::sqrt(0.5)}) < 1e-5);
  const view::BodyPose* arm = body(r, "rupperarm");
  CHECK_THAT(arm->pos[0], WithinAbs(-7.98, 1e-9));
  CHECK_THAT(arm->pos[1], WithinAbs(0.892, 1e-9));
  CHECK_THAT(arm->pos[2], WithinAbs(0.463232, 1e-9));
  const view::BodyPose* foot = body(r, "lfoot");
  CHECK_THAT(foot->pos[0], WithinAbs(-7.975, 1e-9));
  CHECK_THAT(foot->pos[2], WithinAbs(0.0132322, 1e-9));

  // the 46 updates (RDS) that follow fit the graph and move the robot: message 5 has the torso
  // at (-8.00002, 1, 0.379336), falling; from message 38 on a trainer command has it at (-6, 1, 0.4)
  tracker.feed(parsed(messages[4].message));
  CHECK_THAT(body(tracker.view().robots.at(0), "torso")->pos[0], WithinAbs(-8.00002, 1e-9));
  CHECK_THAT(body(tracker.view().robots.at(0), "torso")->pos[2], WithinAbs(0.379336, 1e-9));
  for (std::size_t i = 5; i < messages.size(); ++i) {
    const auto result = tracker.feed(parsed(messages[i].message));
    CHECK(result == view::FeedResult::applied);
  }
  CHECK(tracker.messages() == 50);
  // the real server's updates carry only the transforms that changed
  CHECK(!tracker.updates_complete());
  const view::RobotView& later = tracker.view().robots.at(0);
  CHECK(later.bodies.size() == 12);
  CHECK_THAT(body(later, "torso")->pos[0], WithinAbs(-6.0, 1e-9));
  CHECK_THAT(body(later, "torso")->pos[1], WithinAbs(1.0, 1e-9));
  CHECK_THAT(body(later, "torso")->pos[2], WithinAbs(0.4, 1e-9));
}

TEST_CASE("an update without a full state, or of another shape, asks for the full state", "[unit]") {
  const auto messages = test::read_transcript("monitor.txt", "S2M");
  view::SceneTracker tracker;
  // an RDS first: nothing to apply it to
  CHECK(tracker.feed(parsed(messages[10].message)) == view::FeedResult::need_full_state);
  CHECK(!tracker.has_graph());
  CHECK(tracker.last_error().find("before any full state") != std::string::npos);
  // the full state before the robot joined (message 2), then an update with the robot: the shape differs
  tracker.feed(parsed(messages[1].message));
  CHECK(tracker.view().robots.empty());
  CHECK(tracker.feed(parsed(messages[10].message)) == view::FeedResult::need_full_state);
  INFO(tracker.last_error());
  CHECK(tracker.last_error().find("update has") != std::string::npos);
  // a full state repairs it
  CHECK(tracker.feed(parsed(messages[3].message)) == view::FeedResult::applied);
  CHECK(tracker.feed(parsed(messages[10].message)) == view::FeedResult::applied);
  CHECK(tracker.view().robots.size() == 1);
  // a header alone changes the time only
  CHECK(tracker.feed(parsed("((time 12.5))")) == view::FeedResult::no_scene);
  CHECK(tracker.view().time == 12.5);
  CHECK(tracker.view().robots.size() == 1);
}

TEST_CASE("gaitswarm-sim's monitor messages give back its physics state", "[unit]") {
  const sim::physics::SimModel model = sim::physics::make_sim_model();
  sim::physics::World world(model);
  const sim::physics::RobotId a = world.add_robot(0, sim::physics::Team::left, 3);
  const sim::physics::RobotId b = world.add_robot(4, sim::physics::Team::right, 7);
  world.beam(a, -4.0, 2.0, 0.0);
  world.beam(b, 3.0, -1.5, 45.0);
  for (int i = 0; i < 30; ++i) world.step();

  view::SceneTracker tracker;
  // what the monitor port writes, through the wire text and back
  const std::string full = proto::format_monitor_message(sim::net::monitor_full_state(world, model, {}, {"Alpha", "Beta"}));
  REQUIRE(tracker.feed(parsed(full)) == view::FeedResult::applied);
  CHECK(!tracker.updates_complete());  // no update seen yet

  auto check_robots = [&](const view::SceneView& v) {
    REQUIRE(v.robots.size() == 2);
    for (const auto& r : v.robots) {
      const sim::physics::RobotId id = r.side == "left" ? a : b;
      CHECK(r.unum == world.robot_unum(id));
      CHECK(r.type == world.robot_type(id));
      CHECK(r.team == (r.side == "left" ? "Alpha" : "Beta"));
      const auto& type = world.robot_model(id);
      // the bodies drawn as meshes: torso, head, arms, thighs, shanks, feet (no toes, no joint bodies)
      CHECK(r.bodies.size() == 12);
      for (const auto& pose : r.bodies) {
        const int index = type.body_index(pose.name);
        REQUIRE(index >= 0);
        const sim::physics::BodyState s = world.body_state(id, index);
        // %g keeps 6 significant digits: 1e-5 m at 10 m from the centre
        for (int k = 0; k < 3; ++k) CHECK_THAT(pose.pos[static_cast<std::size_t>(k)], WithinAbs(s.pos[k], 2e-5));
        const Eigen::Quaterniond q(s.rot);
        CHECK(angle_between(pose.quat, {q.x(), q.y(), q.z(), q.w()}) < 1e-4);
      }
    }
  };
  check_robots(tracker.view());

  // 20 cycles later, an update (RDS) moves every body to the new state
  for (int i = 0; i < 20; ++i) world.step();
  const std::string update = proto::format_monitor_message(sim::net::monitor_update(world, model, {}, {"Alpha", "Beta"}));
  REQUIRE(tracker.feed(parsed(update)) == view::FeedResult::applied);
  // gaitswarm-sim's updates carry every transform
  CHECK(tracker.updates_complete());
  check_robots(tracker.view());
  const auto ball = world.ball_state();
  REQUIRE(tracker.view().ball.has_value());
  CHECK_THAT((*tracker.view().ball)[0], WithinAbs(ball.pos.x(), 1e-5));
  CHECK_THAT((*tracker.view().ball)[2], WithinAbs(ball.pos.z(), 1e-5));
}
