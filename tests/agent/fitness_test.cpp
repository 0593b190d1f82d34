#include "agent/runtime/fitness.hpp"

#include <catch2/catch.hpp>

using gs::agent::runtime::FitnessOptions;
using gs::agent::runtime::score;
using gs::agent::runtime::TrialRecord;

TEST_CASE("a robot that does not move scores f_dis = 0", "[unit][fitness]") {
  TrialRecord r;
  r.start = r.end = {-5.0, 1.0};
  const auto t = score(r, FitnessOptions{});
  CHECK(t.f_dis == 0.0);
  CHECK(t.F == 0.0);
}

TEST_CASE("hand-worked fitness of a short trial", "[unit][fitness]") {
  TrialRecord r;
  r.start = {0.0, 0.0};
  r.end = {3.0, 4.0};  // 5 m
  r.zmp_expected = {{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}};
  r.zmp_measured = {{0.0, 0.0}, {1.3, 1.4}, {2.0, -0.1}};  // errors 0, 0.5, 0.1
  r.shake_xf = {0.01, -0.05, 0.029, 0.03};               // the last two: one under, one at the threshold
  r.fell = true;
  FitnessOptions o;
  o.gamma1 = 2.0;
  o.gamma2 = 0.5;
  o.gamma3 = 0.25;
  o.shake_threshold = 0.03;
  o.shake_penalty = 3.0;
  o.fall_penalty = 7.0;
  const auto t = score(r, o);
  CHECK(t.f_dis == Approx(5.0));
  CHECK(t.f_zmp == Approx(0.6));
  CHECK(t.f_shake == Approx(6.0));  // -0.05 and 0.03 (not strictly below th) are penalised
  CHECK(t.f_falling == 7.0);
  CHECK(t.F == Approx(2.0 * 5.0 - 0.5 * 0.6 - 0.25 * 6.0 - 7.0));
}

TEST_CASE("f_zmp is zero when the measured ZMP equals the expected one", "[unit][fitness]") {
  TrialRecord r;
  for (int k = 0; k < 100; ++k) r.zmp_expected.emplace_back(0.01 * k, 0.05 * (k % 2 ? 1 : -1));
  r.zmp_measured = r.zmp_expected;
  CHECK(score(r, FitnessOptions{}).f_zmp == 0.0);
}

TEST_CASE("progress along a direction counts backwards walking as negative", "[unit][fitness]") {
  TrialRecord r;
  r.start = {0.0, 0.0};
  r.end = {-1.0, 0.5};
  FitnessOptions o;
  o.direction = Eigen::Vector2d(1.0, 0.0);
  CHECK(score(r, o).f_dis == Approx(-1.0));
}

TEST_CASE("bad fitness options and records are rejected by name", "[unit][fitness]") {
  FitnessOptions o;
  o.gamma2 = -1.0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("gamma2"));
  TrialRecord r;
  r.zmp_expected.resize(3);
  r.zmp_measured.resize(2);
  CHECK_THROWS_WITH(score(r, FitnessOptions{}), Catch::Contains("3 expected"));
}

TEST_CASE("target score: a reached target scores its speed, one not reached the distance made good per second allowed", "[unit][fitness]") {
  using gs::agent::runtime::target_score;
  using gs::agent::runtime::TargetWalk;
  // 15 m in 21.27 s: the paper's Table 3, 30 deg row (0.705 m/s)
  CHECK(target_score(TargetWalk{15.0, 0.15, true, 21.27, false}, 30.0, 5.0) == Approx(15.0 / 21.27));
  // 4 m to go of 6 after the 12 s allowed: 2 m / 12 s
  CHECK(target_score(TargetWalk{6.0, 4.0, false, 12.0, false}, 12.0, 5.0) == Approx(2.0 / 12.0));
  // walking away from it scores below zero; a fall costs f_falling on top
  CHECK(target_score(TargetWalk{6.0, 7.0, false, 12.0, false}, 12.0, 5.0) == Approx(-1.0 / 12.0));
  CHECK(target_score(TargetWalk{6.0, 4.8, false, 3.0, true}, 12.0, 5.0) == Approx(1.2 / 12.0 - 5.0));
  // an arrival at the last moment scores (almost) what a walk that just missed it scores
  const double just_in = target_score(TargetWalk{6.0, 0.2, true, 12.0, false}, 12.0, 5.0);
  const double just_out = target_score(TargetWalk{6.0, 0.21, false, 12.0, false}, 12.0, 5.0);
  CHECK(just_in == Approx(0.5));
  CHECK(just_in - just_out == Approx(0.21 / 12.0));
  // faster is better
  CHECK(target_score(TargetWalk{6.0, 0.2, true, 8.0, false}, 12.0, 5.0) > just_in);
  CHECK_THROWS_WITH(target_score(TargetWalk{6.0, 0.2, true, 0.0, false}, 12.0, 5.0), Catch::Contains("time"));
  CHECK_THROWS_WITH(target_score(TargetWalk{6.0, 4.0, false, 1.0, false}, 0.0, 5.0), Catch::Contains("max_time"));
}
