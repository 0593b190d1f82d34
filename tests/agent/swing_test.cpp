#include "agent/walk/swing.hpp"

#include <catch2/catch.hpp>
#include <algorithm>

TEST_CASE("the swing foot starts and lands flat with zero height and zero vertical velocity", "[unit][swing]") {
  const gs::agent::walk::Pose2 from{-0.07, 0.055, 0.0}, to{0.07, 0.06, 0.2};
  const double h = 0.083, T = 0.168;
  for (double tau : {0.0, T}) {
    const auto s = gs::agent::walk::swing_foot(from, to, h, T, tau);
    INFO("tau = " << tau);
    CHECK(s.pose.z == 0.0);
    CHECK(s.velocity.norm() == Approx(0.0).margin(1e-15));
  }
  CHECK(gs::agent::walk::swing_foot(from, to, h, T, 0.0).pose.x == from.x);
  CHECK(gs::agent::walk::swing_foot(from, to, h, T, T).pose.x == Approx(to.x));
  CHECK(gs::agent::walk::swing_foot(from, to, h, T, T).pose.yaw == Approx(0.2));
  // highest at mid-swing, never above Hsw
  CHECK(gs::agent::walk::swing_foot(from, to, h, T, T / 2).pose.z == Approx(h));
  for (int i = 0; i <= 100; ++i) CHECK(gs::agent::walk::swing_foot(from, to, h, T, T * i / 100.0).pose.z <= h + 1e-15);
  // the reported velocity is the derivative of the pose, and near the ends the vertical speed vanishes
  const double e = 1e-6;
  for (double tau : {0.01, 0.05, 0.1, 0.15}) {
    const auto a = gs::agent::walk::swing_foot(from, to, h, T, tau - e), b = gs::agent::walk::swing_foot(from, to, h, T, tau + e);
    const auto s = gs::agent::walk::swing_foot(from, to, h, T, tau);
    CHECK((b.pose.z - a.pose.z) / (2 * e) == Approx(s.velocity.z()).epsilon(1e-6));
    CHECK((b.pose.x - a.pose.x) / (2 * e) == Approx(s.velocity.x()).epsilon(1e-6));
  }
  // near lift-off the vertical speed grows linearly from zero: dz/dt = 32 Hsw tau / Ts^2
  CHECK(gs::agent::walk::swing_foot(from, to, h, T, 1e-4).velocity.z() == Approx(32 * h * 1e-4 / (T * T)).epsilon(3e-3));
}

TEST_CASE("a ramped swing profile: zero speed at the ends, a flat top of 1 / (1 - ramp) times the mean", "[unit][swing]") {
  const gs::agent::walk::Pose2 from{-0.1, 0.05, 0.0}, to{0.1, 0.05, 0.0};
  const double T = 0.15, mean = 0.2 / T;
  for (double ramp : {0.1, 0.25, 0.5}) {
    INFO("ramp " << ramp);
    CHECK(gs::agent::walk::swing_foot(from, to, 0.01, T, 0.0, ramp).pose.x == Approx(from.x));
    CHECK(gs::agent::walk::swing_foot(from, to, 0.01, T, T, ramp).pose.x == Approx(to.x));
    CHECK(gs::agent::walk::swing_foot(from, to, 0.01, T, 0.0, ramp).velocity.x() == Approx(0.0).margin(1e-12));
    CHECK(gs::agent::walk::swing_foot(from, to, 0.01, T, T, ramp).velocity.x() == Approx(0.0).margin(1e-12));
    // the flat top (at mid-swing), and nowhere faster
    CHECK(gs::agent::walk::swing_foot(from, to, 0.01, T, T / 2, ramp).velocity.x() == Approx(mean / (1.0 - ramp)));
    double fastest = 0.0, last_x = from.x;
    for (int i = 0; i <= 300; ++i) {
      const auto s = gs::agent::walk::swing_foot(from, to, 0.01, T, T * i / 300.0, ramp);
      fastest = std::max(fastest, s.velocity.x());
      CHECK(s.pose.x >= last_x - 1e-15);  // never backwards
      last_x = s.pose.x;
    }
    CHECK(fastest <= mean / (1.0 - ramp) + 1e-9);
    // the reported velocity is the derivative of the position, across the ramp's ends too
    const double e = 1e-7;
    for (double s : {0.5 * ramp, ramp - 1e-3, ramp + 1e-3, 0.5, 1.0 - ramp + 1e-3}) {
      const auto a = gs::agent::walk::swing_foot(from, to, 0.01, T, T * s - e, ramp), b = gs::agent::walk::swing_foot(from, to, 0.01, T, T * s + e, ramp);
      CHECK((b.pose.x - a.pose.x) / (2 * e) == Approx(gs::agent::walk::swing_foot(from, to, 0.01, T, T * s, ramp).velocity.x()).epsilon(1e-5));
    }
  }
  // ramp 0 is the quintic smoothstep: 1.875 times the mean at mid-swing
  CHECK(gs::agent::walk::swing_foot(from, to, 0.01, T, T / 2, 0.0).velocity.x() == Approx(1.875 * mean));
}
