// The walk driver and the placement against a scripted robot (no server): a robot whose joints
// move exactly by the commanded velocity times the cycle, that names itself a few cycles after
// joining, and a trainer that records what it is told. What must hold is what rcssserver3d and
// gaitswarm-sim rely on: the trainer's reset and move address the robot by the number the
// server gave it, the monitor's yaw is measured from +y (the walk's heading from +x), the beam
// goes in the same message as the hinge commands, and the walk starts from fresh ground truth.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <variant>

#include "agent/runtime/walk_driver.hpp"
#include "agent/walk/gait_params.hpp"
#include "common/robot_model.hpp"

namespace {

using gs::agent::runtime::RobotLink;
using gs::agent::runtime::StateEstimator;

constexpr double kPi = std::numbers::pi;

// A robot that follows its commands exactly and stands wherever it is put.
class ScriptedRobot final : public RobotLink {
 public:
  explicit ScriptedRobot(int names_itself_after = 2, bool ground_truth = true)
      : type_(gs::model::nao_models().type(0)), estimator_(type_), name_after_(names_itself_after),
        ground_truth_(ground_truth), angle_(type_.joints.size(), 0.3) {
    perceive();
  }
  const gs::agent::runtime::RobotState& state() const override { return estimator_.state(); }
  const StateEstimator& estimator() const override { return estimator_; }
  StateEstimator& estimator() override { return estimator_; }
  const gs::model::RobotType& robot_type() const override { return type_; }
  int requested_unum() const override { return 0; }
  long cycles() const override { return cycles_; }
  void step(const std::vector<gs::proto::Command>& commands) override {
    replies.push_back(commands);
    for (const auto& c : commands) {
      if (const auto* h = std::get_if<gs::proto::HingeCommand>(&c)) move_joint(*h);
      if (const auto* b = std::get_if<gs::proto::BeamCommand>(&c)) {
        x = b->x;
        y = b->y;
        heading = b->angle;
      }
    }
    perceive();
  }
  void step(const std::vector<gs::proto::HingeCommand>& hinges) override {
    step(std::vector<gs::proto::Command>(hinges.begin(), hinges.end()));
  }
  // what the trainer does to the robot, at the next perception
  void reset_to(double rx, double ry, double monitor_yaw) {
    std::fill(angle_.begin(), angle_.end(), 0.0);
    x = rx;
    y = ry;
    heading = monitor_yaw + kPi / 2;
  }
  void move_to(double rx, double ry, double monitor_yaw) {
    x = rx;
    y = ry;
    heading = monitor_yaw + kPi / 2;
  }
  double angle(std::size_t joint) const { return angle_[joint]; }

  std::vector<std::vector<gs::proto::Command>> replies;
  double x = 3.0, y = -2.0, heading = 1.0;  // where the server dropped it

 private:
  void move_joint(const gs::proto::HingeCommand& h) {
    const int j = type_.joint_index(h.name);
    REQUIRE(j >= 0);
    angle_[static_cast<std::size_t>(j)] += h.velocity * 0.02;
  }
  void perceive() {
    gs::proto::Perception p;
    p.time = 0.02 * static_cast<double>(cycles_);
    if (cycles_ == name_after_) p.game = gs::proto::GameState{7, gs::proto::Side::right, 0, 0, 0.0, "BeforeKickOff"};
    p.gyros.push_back({"torso", {0.0, 0.0, 0.0}});
    p.accels.push_back({"torso", {0.0, 0.0, 9.81}});
    for (std::size_t j = 0; j < type_.joints.size(); ++j) p.joints.push_back({type_.joints[j].perceptor, angle_[j]});
    p.frps.push_back({"lf", {0.0, 0.0, -0.01}, {0.0, 0.0, 22.6}});
    p.frps.push_back({"rf", {0.0, 0.0, -0.01}, {0.0, 0.0, 22.6}});
    if (ground_truth_) {
      gs::proto::Vision v;
      v.mypos = gs::proto::Vec3{x, y, 0.55};
      v.myorien = heading;
      p.vision = v;
    }
    estimator_.update(p);
    ++cycles_;
  }
  const gs::model::RobotType& type_;
  StateEstimator estimator_;
  long name_after_;
  bool ground_truth_;
  std::vector<double> angle_;
  long cycles_ = 0;
};

class RecordingTrainer final : public gs::agent::runtime::TrainerLink {
 public:
  RecordingTrainer(ScriptedRobot& robot, bool reset) : robot_(robot), reset_(reset) {}
  bool supports_reset() const override { return reset_; }
  void send(const std::vector<gs::proto::TrainerCommand>& commands) override {
    for (const auto& c : commands) {
      sent.push_back(c);
      sent_at.push_back(robot_.replies.size());
      if (const auto* a = std::get_if<gs::proto::AgentCommand>(&c)) {
        if (a->reset) robot_.reset_to(a->reset->x, a->reset->y, a->reset->yaw);
        if (a->move) robot_.move_to(a->move->pos[0], a->move->pos[1], a->move->yaw);
      }
    }
  }
  int drain() override { return ++drains; }
  std::vector<gs::proto::TrainerCommand> sent;
  std::vector<std::size_t> sent_at;  // replies the robot had sent when the command went
  int drains = 0;

 private:
  ScriptedRobot& robot_;
  bool reset_;
};

gs::agent::runtime::WalkSetup setup_at(double x, double y) {
  gs::agent::runtime::WalkSetup s;
  s.start_x = x;
  s.start_y = y;
  return s;
}

std::size_t hinge_count(const std::vector<gs::proto::Command>& reply) {
  std::size_t n = 0;
  for (const auto& c : reply) n += std::holds_alternative<gs::proto::HingeCommand>(c) ? 1 : 0;
  return n;
}

// the leg joints' largest distance from the gait's standing pose, rad
double off_stand(const ScriptedRobot& robot, const gs::agent::runtime::WalkDriver& driver) {
  double worst = 0.0;
  for (std::size_t k = 0; k < 12; ++k)
    worst = std::max(worst, std::abs(robot.angle(driver.legs()[k]) - driver.stand().joints[k]));
  return worst;
}

}  // namespace

TEST_CASE("place_robot with the reset trainer: addressed by the server's number, yaw from +y, joints from zero",
          "[walk_driver]") {
  ScriptedRobot robot(3);
  RecordingTrainer trainer(robot, true);
  const auto gait = gs::agent::walk::gait_preset("default");
  const auto setup = setup_at(-4.0, 1.5);
  gs::agent::runtime::WalkDriver driver(robot, &trainer, gait, setup);
  const gs::agent::runtime::Placed placed = gs::agent::runtime::place_robot(driver, setup, 0.25, 2.0);
  REQUIRE(placed.error.empty());

  // one trainer command, after the robot was named (3 empty replies first), for robot 7 of the right team
  REQUIRE(trainer.sent.size() == 1);
  CHECK(trainer.sent_at[0] == 3);
  for (std::size_t r = 0; r < 3; ++r) CHECK(robot.replies[r].empty());
  const auto& cmd = std::get<gs::proto::AgentCommand>(trainer.sent[0]);
  CHECK(cmd.unum == 7);
  CHECK(cmd.team == gs::proto::Side::right);
  REQUIRE(cmd.reset);
  CHECK(cmd.reset->x == -4.0);
  CHECK(cmd.reset->y == 1.5);
  CHECK(cmd.reset->yaw == Approx(0.25 - kPi / 2));
  // the robot ends where it was put, facing the heading asked for, with its legs at the standing pose
  CHECK(placed.start.x() == Approx(-4.0).margin(1e-9));
  CHECK(placed.start.y() == Approx(1.5).margin(1e-9));
  CHECK(robot.heading == Approx(0.25));
  CHECK(off_stand(robot, driver) < 0.01);
  for (std::size_t k = 0; k < 12; ++k) CHECK(driver.targets()[driver.legs()[k]] == driver.stand().joints[k]);
  // the reset, the blend over `prepare` (0.6 s: 30 cycles) and the settle (2 s: 100 cycles) all ran
  CHECK(robot.replies.size() >= 3 + 1 + 30 + 100);
}

TEST_CASE("place_robot with rcssserver3d's trainer: the joints to the stand first, then move just above the ground",
          "[walk_driver]") {
  ScriptedRobot robot(1);
  RecordingTrainer trainer(robot, false);
  const auto gait = gs::agent::walk::gait_preset("default");
  const auto setup = setup_at(-10.0, 0.0);
  gs::agent::runtime::WalkDriver driver(robot, &trainer, gait, setup);
  const double off_before = off_stand(robot, driver);
  const gs::agent::runtime::Placed placed = gs::agent::runtime::place_robot(driver, setup, 0.0, 1.0);
  REQUIRE(placed.error.empty());
  REQUIRE(trainer.sent.size() == 1);
  const auto& cmd = std::get<gs::proto::AgentCommand>(trainer.sent[0]);
  REQUIRE(cmd.move);
  CHECK_FALSE(cmd.reset);
  CHECK(cmd.unum == 7);
  CHECK(cmd.move->pos[0] == -10.0);
  CHECK(cmd.move->pos[2] == Approx(driver.stand().torso.z() + 0.005));
  CHECK(cmd.move->yaw == Approx(-kPi / 2));  // facing +x is -90 degrees on the monitor
  // moved after the blend to the stand: the 30 blend cycles ran before it
  CHECK(trainer.sent_at[0] >= 1 + 30);
  CHECK(off_before > 0.1);
  CHECK(off_stand(robot, driver) < 0.01);
  CHECK(placed.start.x() == Approx(-10.0).margin(1e-9));
  CHECK(trainer.drains > 0);
}

TEST_CASE("place_robot with move_start and the reset trainer: reset, the blend to the stand, then move as rcssserver3d's start",
          "[walk_driver]") {
  ScriptedRobot robot(3);
  RecordingTrainer trainer(robot, true);
  const auto gait = gs::agent::walk::gait_preset("default");
  auto setup = setup_at(-4.0, 1.5);
  setup.move_start = true;
  gs::agent::runtime::WalkDriver driver(robot, &trainer, gait, setup);
  const gs::agent::runtime::Placed placed = gs::agent::runtime::place_robot(driver, setup, 0.25, 1.0);
  REQUIRE(placed.error.empty());
  // two commands: the reset once the robot is named (3 empty replies), the move after the 30 blend cycles
  REQUIRE(trainer.sent.size() == 2);
  const auto& reset = std::get<gs::proto::AgentCommand>(trainer.sent[0]);
  const auto& move = std::get<gs::proto::AgentCommand>(trainer.sent[1]);
  REQUIRE(reset.reset);
  REQUIRE(move.move);
  CHECK_FALSE(move.reset);
  CHECK(trainer.sent_at[0] == 3);
  CHECK(trainer.sent_at[1] >= trainer.sent_at[0] + 1 + 30);
  CHECK(move.unum == 7);
  CHECK(move.team == gs::proto::Side::right);
  CHECK(move.move->pos[0] == -4.0);
  CHECK(move.move->pos[1] == 1.5);
  CHECK(move.move->pos[2] == Approx(driver.stand().torso.z() + 0.005));
  CHECK(move.move->yaw == Approx(0.25 - kPi / 2));
  CHECK(placed.start.x() == Approx(-4.0).margin(1e-9));
  CHECK(off_stand(robot, driver) < 0.01);
}

TEST_CASE("place_robot without a trainer beams, in the same message as the hinge commands", "[walk_driver]") {
  ScriptedRobot robot(1);
  const auto gait = gs::agent::walk::gait_preset("default");
  const auto setup = setup_at(-6.0, 2.0);
  gs::agent::runtime::WalkDriver driver(robot, nullptr, gait, setup);
  const gs::agent::runtime::Placed placed = gs::agent::runtime::place_robot(driver, setup, 0.5, 0.4);
  REQUIRE(placed.error.empty());
  std::size_t beams = 0;
  for (const auto& reply : robot.replies)
    for (const auto& c : reply)
      if (const auto* b = std::get_if<gs::proto::BeamCommand>(&c)) {
        ++beams;
        CHECK(b->x == -6.0);
        CHECK(b->y == 2.0);
        CHECK(b->angle == 0.5);  // the beam's angle is the walk's heading (from +x)
        CHECK(hinge_count(reply) == robot.robot_type().joints.size());
      }
  CHECK(beams == 1);
  CHECK(placed.start.x() == Approx(-6.0).margin(1e-9));
}

TEST_CASE("place_robot names what is missing: no number from the server, no ground truth", "[walk_driver]") {
  const auto gait = gs::agent::walk::gait_preset("default");
  const auto setup = setup_at(-10.0, 0.0);
  {
    ScriptedRobot robot(1000);  // never names itself
    RecordingTrainer trainer(robot, true);
    gs::agent::runtime::WalkDriver driver(robot, &trainer, gait, setup);
    const gs::agent::runtime::Placed placed = gs::agent::runtime::place_robot(driver, setup, 0.0, 1.0);
    CHECK(placed.error.find("uniform number after 25 cycles") != std::string::npos);
    CHECK(trainer.sent.empty());
    CHECK(robot.replies.size() == 25);
  }
  {
    ScriptedRobot robot(1, false);
    RecordingTrainer trainer(robot, true);
    gs::agent::runtime::WalkDriver driver(robot, &trainer, gait, setup);
    const gs::agent::runtime::Placed placed = gs::agent::runtime::place_robot(driver, setup, 0.0, 1.0);
    CHECK(placed.error.find("--sense-mypos") != std::string::npos);
  }
}

TEST_CASE("the walk driver keeps its commands in flight for the time they are meant for", "[walk_driver]") {
  ScriptedRobot robot(1);
  auto gait = gs::agent::walk::gait_preset("default");
  gait.lead = 0.04;
  gs::agent::runtime::WalkDriver driver(robot, nullptr, gait, setup_at(-10.0, 0.0));
  const auto sent0 = driver.send(driver.stand(), 0.0);
  const auto sent1 = driver.send(driver.stand(), 0.02);
  // nothing is meant for now; what was sent at 0 is meant for 0.04, at 0.02 for 0.06
  CHECK_FALSE(driver.arriving(0.02));
  const auto at4 = driver.arriving(0.04);
  REQUIRE(at4);
  CHECK(*at4 == sent0);
  const auto at6 = driver.arriving(0.06);
  REQUIRE(at6);
  CHECK(*at6 == sent1);
  CHECK_FALSE(driver.arriving(0.04));  // dropped once a later time was asked for
  // what was sent is the standing pose as the controller clamps it (within 0.2 deg of a limit
  // where the pose touches one)
  for (std::size_t k = 0; k < 12; ++k) {
    CHECK(sent0[k] == driver.control().clamp_target(driver.legs()[k], driver.stand().joints[k]));
    CHECK(sent0[k] == Approx(driver.stand().joints[k]).margin(0.0035));
  }
  CHECK(robot.replies.size() == 2);
  CHECK(hinge_count(robot.replies[0]) == robot.robot_type().joints.size());
}

TEST_CASE("draw_perturbation: seeded draws inside their ranges, the same seed the same draws, seed 0 none", "[walk_driver]") {
  using gs::agent::runtime::draw_perturbation;
  gs::agent::runtime::Perturbation p;
  p.heading = 0.05;
  p.delay = 0.3;
  p.gyro_jitter = 1e-4;
  // seed 0: nothing drawn
  const auto none = draw_perturbation(p, 10.0);
  CHECK(none.heading == 0.0);
  CHECK(none.delay == 0.0);
  CHECK(none.jitter_seed == 0);
  CHECK(none.jolt_start < 0.0);
  CHECK(none.clock_at < 0.0);
  double lo = 1.0, hi = -1.0, dmax = 0.0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    p.seed = seed;
    const auto d = draw_perturbation(p, 10.0);
    const auto again = draw_perturbation(p, 10.0);
    REQUIRE(d.heading == again.heading);
    REQUIRE(d.delay == again.delay);
    REQUIRE(d.jitter_seed == again.jitter_seed);
    REQUIRE(std::abs(d.heading) <= 0.05);
    REQUIRE(d.delay >= 0.0);
    REQUIRE(d.delay <= 0.3);
    REQUIRE(d.jitter_seed != 0);
    // no jolt and no clock step unless asked for
    REQUIRE(d.jolt_start < 0.0);
    REQUIRE(d.clock_at < 0.0);
    lo = std::min(lo, d.heading);
    hi = std::max(hi, d.heading);
    dmax = std::max(dmax, d.delay);
  }
  // 200 uniform draws cover most of the range on both sides
  CHECK(lo < -0.04);
  CHECK(hi > 0.04);
  CHECK(dmax > 0.25);
  // a jolt and a clock step fall inside the walk (1 s after its start, 1 s before its end)
  p.seed = 3;
  p.jolt = 0.1;
  p.clock_step = 0.01;
  const auto j = draw_perturbation(p, 10.0);
  CHECK(j.jolt_start >= 1.0);
  CHECK(j.jolt_start <= 9.0);
  CHECK(std::abs(j.jolt_pitch) == Approx(0.1));
  CHECK(std::abs(j.jolt_roll) == Approx(0.05));
  CHECK(j.clock_at >= 1.0);
  CHECK(j.clock_at <= 9.0);
  CHECK(std::abs(j.clock_step) == Approx(0.01));
}
