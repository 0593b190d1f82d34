// Dynamics against the real server: the open-loop squat of motion_squat.jsonl (schedule in
// PROTOCOL.md), replayed with the real session's timing, must reproduce the recorded joint
// angles, foot forces and head height.
#include "sim_server/physics/world.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

namespace {

using gs::sim::physics::RobotId;
using gs::sim::physics::World;
constexpr double deg = 180.0 / std::numbers::pi;

// the agent prints 4 decimals and the server parses a float
double wire(double v) { return static_cast<double>(static_cast<float>(std::round(v * 1e4) / 1e4)); }

void reply(World& w, RobotId id, int k) {
  if (k < 50) {
    w.set_effector(id, "he1", 0.0);
    w.set_effector(id, "lle3", 0.0);
    w.set_effector(id, "rle3", 0.0);
    return;
  }
  const double j = k - 50;
  const double a = 0.8 * std::sin(2.0 * std::numbers::pi * j / 100.0);
  const double arm = 2.0 * std::sin(2.0 * std::numbers::pi * j / 50.0);
  for (const char* side : {"l", "r"}) {
    const std::string s(side);
    w.set_effector(id, s + "le3", wire(a));
    w.set_effector(id, s + "le4", wire(-2.0 * a));
    w.set_effector(id, s + "le5", wire(a));
  }
  w.set_effector(id, "lae1", wire(arm));
  w.set_effector(id, "rae1", wire(-arm));
  w.set_effector(id, "he1", wire(std::sin(2.0 * std::numbers::pi * j / 40.0)));
}

struct Rms {
  double sum = 0.0;
  int n = 0;
  void add(double e) { sum += e * e; ++n; }
  [[nodiscard]] double value() const { return n > 0 ? std::sqrt(sum / n) : 0.0; }
};



struct Figures {
  Rms joints, force, head, acc, gyr;
};

std::vector<nlohmann::json> recording() {
  std::ifstream in(std::string(GS_TEST_DATA_DIR) + "/motion_squat.jsonl");
  REQUIRE(in.good());
  std::vector<nlohmann::json> rec;
  std::string line;
  std::getline(in, line);  // the run description
  while (std::getline(in, line))
    if (!line.empty()) rec.push_back(nlohmann::json::parse(line));
  return rec;
}

Figures replay(const gs::sim::physics::SimModel& model, const std::vector<nlohmann::json>& rec) {
  World w(model);
  const RobotId id = w.add_robot(0, gs::sim::physics::Team::left, 1);
  const auto& t = w.robot_model(id);

  // session: scene (first perception after 2 steps), init, beam in reply to the second
  // perception; message k = 0 is the perception after the beam was sent
  w.step();
  w.step();
  w.step();
  w.beam(id, -5.0, 0.0, 0.0);
  w.step();

  Figures f;
  for (int k = 0; k < 450; ++k) {
    if (k >= 50) {
      const auto& r = rec[static_cast<std::size_t>(k - 50)];
      const auto& p = w.perception(id);
      for (std::size_t j = 0; j < t.joints.size(); ++j)
        f.joints.add(p.joint_angles[j] * deg - r["hj"][t.joints[j].perceptor].get<double>());
      // foot-force sum: the vertical (foot z) forces of both feet, 0 for a foot in the air
      double f_sim = 0.0;
      for (const auto& s : p.frp) f_sim += s.force.z();
      double f_rec = 0.0;
      if (r.contains("frp"))
        for (const auto& [name, v] : r["frp"].items()) f_rec += v[5].get<double>();
      f.force.add(f_sim - f_rec);
      if (r.contains("mypos")) f.head.add(w.camera_position(id).z() - r["mypos"][2].get<double>());
      for (std::size_t a = 0; a < 3; ++a) {
        f.acc.add(p.acc[static_cast<int>(a)] - r["acc"][a].get<double>());
        f.gyr.add(p.gyro[static_cast<int>(a)] * deg - r["gyr"][a].get<double>());
      }
    }
    reply(w, id, k);
    w.step();
  }
  return f;
}

}  // namespace

TEST_CASE("the squat replay reproduces the real server's joint angles, foot forces and head height", "[replay]") {
  const auto rec = recording();
  REQUIRE(rec.size() == 400);
  const Figures f = replay(gs::sim::physics::make_sim_model(), rec);
  // the recording prints 2 decimals: the RMS of pure rounding is 0.0029 deg, N, m/s^2, deg/s
  // and 2.9 mm for the head height
  WARN("squat replay RMS: joints " << f.joints.value() << " deg, foot-force sum " << f.force.value() << " N, head height "
                                   << 1000.0 * f.head.value() << " mm, ACC " << f.acc.value() << " m/s^2, GYR " << f.gyr.value()
                                   << " deg/s");
  CHECK(f.joints.n == 400 * 22);
  CHECK(f.head.n > 130);
  CHECK(f.joints.value() < 1.0);
  CHECK(f.force.value() < 5.0);
  CHECK(f.head.value() < 0.005);
  // the sensor laws too: ACC sampled before the step, unfiltered; GYR in the torso frame
  CHECK(f.acc.value() < 0.05);
  CHECK(f.gyr.value() < 0.05);
}

TEST_CASE("the squat replay notices a wrong command latency or motor", "[replay]") {
  const auto rec = recording();
  SECTION("commands acting one cycle early") {
    auto model = gs::sim::physics::make_sim_model();
    model.world.action_delay_cycles = 0;
    CHECK(replay(model, rec).joints.value() > 0.1);
  }
  SECTION("a weaker motor") {
    auto model = gs::sim::physics::make_sim_model();
    model.robots.joint.max_force = 0.5;
    const Figures f = replay(model, rec);
    CHECK((f.joints.value() > 0.1 || f.force.value() > 1.0));
  }
  SECTION("an unfiltered accelerometer is what the real server has") {
    auto model = gs::sim::physics::make_sim_model();
    model.world.acc_filter = 0.9;
    CHECK(replay(model, rec).acc.value() > 0.05);
  }
}
