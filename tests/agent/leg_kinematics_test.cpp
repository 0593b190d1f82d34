#include "agent/walk/leg_kinematics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>

using gs::agent::walk::IkResult;
using gs::agent::walk::LegAngles;
using gs::agent::walk::LegGeometry;
using gs::agent::walk::Side;

namespace {

constexpr double deg = std::numbers::pi / 180.0;
constexpr unsigned seed = 20261213;

double pose_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.translation() - b.translation()).norm(), (a.linear() - b.linear()).norm());
}

LegAngles random_in_limits(const LegGeometry& g, Side side, std::mt19937_64& rng, double margin) {
  LegAngles q{};
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& j = g.leg(side).joints[i];
    std::uniform_real_distribution<double> u(j.min + margin, j.max - margin);
    q[i] = u(rng);
  }
  return q;
}

}  // namespace

TEST_CASE("forward kinematics at zero angles puts the sole centre where the model data has it", "[unit][ik]") {
  const auto& type = gs::model::nao_models().type(0);
  const auto g = LegGeometry::from_model(type);
  const Eigen::Isometry3d left = gs::agent::walk::leg_fk(g, Side::left, LegAngles{});
  // lfoot centre (model -0.055, 0.025, -0.375), 0.01 half-thickness: torso frame (0.025, 0.055, -0.385)
  CHECK((left.translation() - Eigen::Vector3d(0.025, 0.055, -0.385)).norm() < 1e-12);
  CHECK(g.ankle_height() == Approx(0.05));
  CHECK(g.sole_length() == Approx(0.16));
  CHECK((g.pelvis() - Eigen::Vector3d(-0.01, 0.0, -0.115)).norm() < 1e-12);
  CHECK(g.max_leg_height() == Approx(0.22).margin(1e-3));
  // every robot type: torso centre above the sole at zero angles as recorded
  for (const auto& t : gs::model::nao_models().types) {
    const auto gt = LegGeometry::from_model(t);
    INFO("type " << t.id);
    CHECK(-gs::agent::walk::leg_fk(gt, Side::right, LegAngles{}).translation().z() == Approx(t.torso_height_standing).margin(1e-9));
  }
}

TEST_CASE("joint signs follow the simulator's conventions", "[unit][ik]") {
  const auto g = LegGeometry::from_model(gs::model::nao_models().type(0));
  const Eigen::Vector3d sole0 = gs::agent::walk::leg_fk(g, Side::left, LegAngles{}).translation();
  // lj3 > 0 swings the leg forward
  CHECK(gs::agent::walk::leg_fk(g, Side::left, LegAngles{0, 0, 0.3, 0, 0, 0}).translation().x() > sole0.x() + 0.05);
  // lj5 > 0 lifts the toes: the foot's x axis points up
  CHECK(gs::agent::walk::leg_fk(g, Side::left, LegAngles{0, 0, 0, 0, 0.3, 0}).linear()(2, 0) > 0.2);
  // lj2 > 0 on the left leg moves the foot outwards (to +y)
  CHECK(gs::agent::walk::leg_fk(g, Side::left, LegAngles{0, 0.3, 0, 0, 0, 0}).translation().y() > sole0.y() + 0.05);
  // lj1 < 0 turns the left toes out (yaw to +z) and the right toes out (yaw to -z)
  const auto yaw = [](const Eigen::Isometry3d& t) { return std::atan2(t.linear()(1, 0), t.linear()(0, 0)); };
  CHECK(yaw(gs::agent::walk::leg_fk(g, Side::left, LegAngles{-0.4, 0, 0, 0, 0, 0})) > 0.1);
  CHECK(yaw(gs::agent::walk::leg_fk(g, Side::right, LegAngles{-0.4, 0, 0, 0, 0, 0})) < -0.1);
}

TEST_CASE("IK(FK(q)) gives back q for random in-limit angles of every robot type", "[property][ik]") {
  std::cout << "leg_kinematics_test seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  for (const auto& type : gs::model::nao_models().types) {
    const auto g = LegGeometry::from_model(type);
    for (Side side : {Side::left, Side::right}) {
      double worst = 0.0;
      for (int n = 0; n < 2000; ++n) {
        // keep away from the knee's straight end, where two knee solutions merge
        LegAngles q = random_in_limits(g, side, rng, 1e-3);
        q[3] = std::min(q[3], -2.0 * deg);
        const IkResult r = gs::agent::walk::leg_ik(g, side, gs::agent::walk::leg_fk(g, side, q));
        if (!r.ok()) {
          std::ostringstream m;
          for (double v : q) m << v << ' ';
          INFO("type " << type.id << " side " << (side == Side::left ? "left" : "right") << " q = " << m.str()
                       << "reachable " << r.reachable << " limit joint " << r.limit_joint);
          REQUIRE(r.ok());
        }
        for (std::size_t i = 0; i < 6; ++i) worst = std::max(worst, std::abs(r.q[i] - q[i]));
      }
      INFO("type " << type.id << (side == Side::left ? " left" : " right"));
      CHECK(worst < 1e-9);
    }
  }
}

TEST_CASE("FK(IK(pose)) round trips to 1e-9 over random reachable sole poses of every robot type", "[property][ik]") {
  std::mt19937_64 rng(seed + 1);
  std::uniform_real_distribution<double> dx(-0.06, 0.06), dy(-0.04, 0.04), dz(0.0, 0.1), ang(-0.25, 0.25);
  for (const auto& type : gs::model::nao_models().types) {
    const auto g = LegGeometry::from_model(type);
    for (Side side : {Side::left, Side::right}) {
      int tried = 0, reached = 0;
      double worst = 0.0;
      const Eigen::Isometry3d home = gs::agent::walk::leg_fk(g, side, LegAngles{});
      while (reached < 1000 && tried < 20000) {
        ++tried;
        // poses around a bent-knee stance: 2-12 cm above the straight-leg sole height
        Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
        target.translation() = home.translation() + Eigen::Vector3d(dx(rng), dy(rng), 0.02 + dz(rng));
        target.linear() = (Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(0.5 * ang(rng), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(0.5 * ang(rng), Eigen::Vector3d::UnitX()))
                              .toRotationMatrix();
        const IkResult r = gs::agent::walk::leg_ik(g, side, target);
        if (!r.reachable) continue;
        ++reached;
        worst = std::max(worst, pose_error(gs::agent::walk::leg_fk(g, side, r.q), target));
      }
      INFO("type " << type.id << (side == Side::left ? " left" : " right") << ": " << reached << " of " << tried);
      CHECK(reached == 1000);
      CHECK(worst < 1e-9);
    }
  }
}

TEST_CASE("poses out of reach are reported, not silently clipped", "[unit][ik]") {
  const auto g = LegGeometry::from_model(gs::model::nao_models().type(0));
  Eigen::Isometry3d target = gs::agent::walk::leg_fk(g, Side::left, LegAngles{});
  // 3 cm below the straight leg: too far
  target.translation().z() -= 0.03;
  const IkResult far = gs::agent::walk::leg_ik(g, Side::left, target);
  CHECK_FALSE(far.reachable);
  CHECK_FALSE(far.ok());
  for (double q : far.q) CHECK(std::isfinite(q));
  // the straight leg itself is reachable but the knee (max 1 deg < the 2.39 deg thigh tilt) is out of limits
  const IkResult straight = gs::agent::walk::leg_ik(g, Side::left, gs::agent::walk::leg_fk(g, Side::left, LegAngles{}));
  CHECK(straight.reachable);
  // a foot turned in by 40 deg needs lj1 beyond its 1 deg limit
  Eigen::Isometry3d turned = gs::agent::walk::leg_fk(g, Side::left, LegAngles{0, 0, 0.4, -0.8, 0.4, 0});
  turned.linear() = Eigen::AngleAxisd(-40 * deg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const IkResult in = gs::agent::walk::leg_ik(g, Side::left, turned);
  CHECK(in.reachable);
  CHECK_FALSE(in.within_limits);
  CHECK(in.limit_joint == 0);
}

TEST_CASE("the whole-body CoM at zero angles is the model's recorded one", "[unit][ik]") {
  for (const auto& type : gs::model::nao_models().types) {
    const auto g = LegGeometry::from_model(type);
    const Eigen::Vector3d c = g.com(LegAngles{}, LegAngles{});
    const Eigen::Vector3d m = type.com_zero_pose;
    INFO("type " << type.id);
    CHECK((c - Eigen::Vector3d(m.y(), -m.x(), m.z())).norm() < 1e-6);
    CHECK(g.mass() == Approx(type.total_mass).margin(1e-6));
  }
}

TEST_CASE("the whole-body CoM follows the shoulder pitch of the arms", "[unit][kinematics]") {
  const auto g = gs::agent::walk::LegGeometry::from_model(gs::model::nao_models().type(0));
  const gs::agent::walk::LegAngles zero{};
  const Eigen::Vector3d forward = g.com(zero, zero);
  CHECK((g.com(zero, zero, {0.0, 0.0}) - forward).norm() == 0.0);
  // both arms down (shoulder pitch -90 degrees): each arm's parts at (forward f, up u) from the
  // shoulder move to (forward u, up -f); worked from the model's arm bodies (type 0):
  // upper arm 0.15 kg at f 0.02, u 0; elbow 0.035 kg at f 0.09, u 0.009; lower arm 0.2 kg at
  // f 0.14, u 0.009; the shoulder sphere 0.07 kg sits on the axis
  const double mf = 0.15 * 0.02 + 0.035 * 0.09 + 0.2 * 0.14, mu = 0.035 * 0.009 + 0.2 * 0.009;
  const Eigen::Vector3d down = g.com(zero, zero, {-std::numbers::pi / 2, -std::numbers::pi / 2});
  CHECK(down.x() - forward.x() == Approx(2.0 * (mu - mf) / g.mass()).margin(1e-9));
  CHECK(down.z() - forward.z() == Approx(2.0 * (-mf - mu) / g.mass()).margin(1e-9));
  CHECK(down.y() == Approx(forward.y()).margin(1e-12));
  // one arm up (its parts go to (forward -u, up f)), one down: the forward offsets add up
  const Eigen::Vector3d mixed = g.com(zero, zero, {std::numbers::pi / 2, -std::numbers::pi / 2});
  CHECK(mixed.x() - forward.x() == Approx(-2.0 * mf / g.mass()).margin(1e-9));
  CHECK(mixed.z() - forward.z() == Approx(-2.0 * mu / g.mass()).margin(1e-9));
}
