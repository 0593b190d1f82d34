#include "agent/walk/feedback.hpp"

#include <catch2/catch.hpp>
#include <cmath>

namespace {

using gs::agent::walk::Side;

const gs::agent::walk::LegGeometry& geometry() {
  static const auto g = gs::agent::walk::LegGeometry::from_model(gs::model::nao_models().type(0));
  return g;
}

gs::agent::walk::LegAngles leg(const gs::agent::walk::WalkTargets& t, Side side) {
  const std::size_t b = side == Side::left ? 0 : 6;
  return {t.joints[b], t.joints[b + 1], t.joints[b + 2], t.joints[b + 3], t.joints[b + 4], t.joints[b + 5]};
}

// the torso's up axis seen from a flat foot: where the joints put the torso over that foot
Eigen::Vector3d torso_up_over_foot(const gs::agent::walk::WalkTargets& t, Side side) {
  const Eigen::Isometry3d sole = gs::agent::walk::leg_fk(geometry(), side, leg(t, side));  // sole in the torso frame
  return sole.linear().transpose() * Eigen::Vector3d::UnitZ();
}

gs::agent::walk::WalkTargets stance() {
  gs::agent::walk::GaitParams p;
  return gs::agent::walk::standing_pose(p, geometry());
}

}  // namespace

TEST_CASE("attitude feedback tilts the torso back against a forward lean and left against a right lean", "[unit][feedback]") {
  const auto base = stance();
  for (Side side : {Side::left, Side::right}) {
    const Eigen::Vector3d up0 = torso_up_over_foot(base, side);
    INFO((side == Side::left ? "left" : "right") << " leg");

    // a forward lean (pitch > 0): each pitch gain moves the torso backward over the foot (up.x falls)
    for (const char* gain : {"k_ankle_pitch", "k_hip_pitch", "k_ankle_pitch_rate"}) {
      INFO(gain);
      gs::agent::walk::GaitParams p;
      p.set(gain, 0.5);
      auto t = base;
      gs::agent::walk::apply_attitude_feedback(p, gs::agent::walk::Attitude{0.1, 0.0, 0.1, 0.0}, t);
      const Eigen::Vector3d up = torso_up_over_foot(t, side);
      CHECK(up.x() < up0.x() - 0.01);
      CHECK(up.y() == Approx(up0.y()).margin(1e-9));
    }
    // a lean to the right (roll > 0): each roll gain moves the torso to the left (up.y grows)
    for (const char* gain : {"k_ankle_roll", "k_hip_roll", "k_ankle_roll_rate"}) {
      INFO(gain);
      gs::agent::walk::GaitParams p;
      p.set(gain, 0.5);
      auto t = base;
      gs::agent::walk::apply_attitude_feedback(p, gs::agent::walk::Attitude{0.0, 0.1, 0.0, 0.1}, t);
      const Eigen::Vector3d up = torso_up_over_foot(t, side);
      CHECK(up.y() > up0.y() + 0.01);
    }
  }
}

TEST_CASE("attitude feedback: hand-worked amounts, the planned lean, stance legs only", "[unit][feedback]") {
  gs::agent::walk::GaitParams p;
  p.k_ankle_pitch = 0.8;
  p.k_ankle_pitch_rate = 0.05;
  p.k_hip_pitch = 0.3;
  p.k_ankle_roll = 0.6;
  p.k_ankle_roll_rate = 0.02;
  p.k_hip_roll = 0.4;
  p.torso_pitch = 0.05;
  gs::agent::walk::WalkTargets t;
  t.phase = gs::agent::walk::SupportPhase::single_support;
  t.support = Side::right;
  gs::agent::walk::apply_attitude_feedback(p, gs::agent::walk::Attitude{0.15, -0.1, 0.5, -0.2}, t);
  // e_pitch = 0.15 - 0.05 = 0.1: ankle -(0.8 * 0.1 + 0.05 * 0.5) = -0.105, hip -0.03
  CHECK(t.joints[6 + 4] == Approx(-0.105));
  CHECK(t.joints[6 + 2] == Approx(-0.03));
  // roll -0.1, rate -0.2: ankle 0.6 * -0.1 + 0.02 * -0.2 = -0.064, hip -0.04
  CHECK(t.joints[6 + 5] == Approx(-0.064));
  CHECK(t.joints[6 + 1] == Approx(-0.04));
  // the swing leg keeps its plan
  for (std::size_t i = 0; i < 6; ++i) CHECK(t.joints[i] == 0.0);
  // in double support both legs get it; zero gains change nothing; NaN is ignored
  t = gs::agent::walk::WalkTargets{};
  t.phase = gs::agent::walk::SupportPhase::double_support;
  gs::agent::walk::apply_attitude_feedback(p, gs::agent::walk::Attitude{0.15, -0.1, 0.5, -0.2}, t);
  CHECK(t.joints[4] == Approx(-0.105));
  CHECK(t.joints[6 + 4] == Approx(-0.105));
  auto u = gs::agent::walk::WalkTargets{};
  gs::agent::walk::apply_attitude_feedback(gs::agent::walk::GaitParams{}, gs::agent::walk::Attitude{0.3, 0.3, 1.0, 1.0}, u);
  gs::agent::walk::apply_attitude_feedback(p, gs::agent::walk::Attitude{std::nan(""), 0.0, 0.0, 0.0}, u);
  for (double q : u.joints) CHECK(q == 0.0);
}

TEST_CASE("CoM feedback moves the torso against the error and keeps the feet where they were", "[unit][feedback]") {
  gs::agent::walk::GaitParams p;
  p.k_com = 0.5;
  const auto base = stance();
  auto t = base;
  gs::agent::walk::apply_com_feedback(geometry(), p, Eigen::Vector2d(0.02, -0.01), t);
  CHECK(t.torso.x() == Approx(base.torso.x() - 0.01));
  CHECK(t.torso.y() == Approx(base.torso.y() + 0.005));
  CHECK(t.pelvis.x() == Approx(base.pelvis.x() - 0.01));
  // the new joints put the soles where the plan has them (FK of the IK, through the moved torso)
  for (Side side : {Side::left, Side::right}) {
    const Eigen::Vector3d sole = t.torso + gs::agent::walk::leg_fk(geometry(), side, leg(t, side)).translation();
    const auto& f = side == Side::left ? t.left : t.right;
    CHECK(sole.x() == Approx(f.x).margin(1e-9));
    CHECK(sole.y() == Approx(f.y).margin(1e-9));
    CHECK(sole.z() == Approx(f.z).margin(1e-9));
  }
  // the error is clamped to 5 cm; no gain, no change
  auto far = base;
  gs::agent::walk::apply_com_feedback(geometry(), p, Eigen::Vector2d(1.0, 0.0), far);
  CHECK(far.torso.x() == Approx(base.torso.x() - 0.025));
  auto none = base;
  gs::agent::walk::apply_com_feedback(geometry(), gs::agent::walk::GaitParams{}, Eigen::Vector2d(0.02, 0.0), none);
  CHECK(none.torso == base.torso);
}

TEST_CASE("the CoM over the stance sole: standing, it is the model CoM's offset less x_f", "[unit][feedback]") {
  gs::agent::walk::GaitParams p;
  p.com_offset = 0.012;
  const gs::agent::walk::WalkEngine engine(p, geometry(), gs::agent::walk::StepRequest{}, 0);
  const auto t = gs::agent::walk::standing_pose(p, geometry());
  const Eigen::Vector2d c = gs::agent::walk::com_over_stance(geometry(), t.joints, t.arms, Eigen::Matrix3d::Identity(), t);
  // the plan puts the pendulum CoM over the feet's middle and the pelvis x_f behind it; the
  // model's CoM is model_com_offset ahead of the pelvis
  CHECK(c.x() == Approx(engine.model_com_offset().x() - p.com_offset).margin(1e-6));
  CHECK(c.y() == Approx(0.0).margin(1e-6));
  // a forward tilt of the torso moves the CoM forward over the feet by about height * tilt
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double dx = gs::agent::walk::com_over_stance(geometry(), t.joints, t.arms, lean, t).x() - c.x();
  CHECK(dx == Approx(0.1 * (engine.pendulum_offset() + p.a0)).epsilon(0.1));
}
