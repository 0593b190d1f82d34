#include "agent/runtime/robot_state.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <Eigen/Geometry>

namespace gs::agent::runtime {

StateEstimator::StateEstimator(const model::RobotType& type) : type_(type) {
  const int head = type.body_index("head");
  head_offset_ = head >= 0 ? type.bodies[static_cast<std::size_t>(head)].pos.z() : 0.155;
  state_.joint_angle.assign(type.joints.size(), 0.0);
  state_.joint_seen.assign(type.joints.size(), false);
}

void StateEstimator::advance_clock(const std::optional<double>& now) {
  RobotState& s = state_;
  long cycles = first_ ? 0 : 1;
  first_ = false;
  if (now && std::isfinite(*now)) {
    if (last_now_) {
      const double step = *now - *last_now_;
      if (step >= 0.035) cycles = std::lround(step / cycle_seconds);
      if (std::abs(step - static_cast<double>(cycles) * cycle_seconds) > 0.002) ++s.clock_irregular;
    }
    last_now_ = *now;
    s.server_time = *now;
  }
  s.cycle += cycles;
  s.time = static_cast<double>(s.cycle) * cycle_seconds;
}

void StateEstimator::update(const proto::Perception& p) {
  RobotState& s = state_;
  const double previous_time = s.time;
  advance_clock(p.time);
  if (p.game) {
    s.play_mode = p.game->play_mode;
    s.game_time = p.game->game_time;
    if (p.game->unum) s.unum = p.game->unum;
    if (p.game->team) s.side = p.game->team;
  }

  // joints, by their perceptor names
  std::fill(s.joint_seen.begin(), s.joint_seen.end(), false);
  for (const auto& j : p.joints) {
    const int i = type_.joint_index(j.name);
    if (i < 0) continue;
    s.joint_angle[static_cast<std::size_t>(i)] = j.angle;
    s.joint_seen[static_cast<std::size_t>(i)] = true;
  }

  // IMU, turned from the model's axes into the torso frame
  if (!p.gyros.empty())
    s.gyro = from_model_axes(Eigen::Vector3d(p.gyros[0].rate[0], p.gyros[0].rate[1], p.gyros[0].rate[2]));
  s.gyro += std::exchange(gyro_nudge_, Eigen::Vector3d::Zero());
  if (!p.accels.empty())
    s.accel = from_model_axes(Eigen::Vector3d(p.accels[0].accel[0], p.accels[0].accel[1], p.accels[0].accel[2]));

  // foot forces: a foot without FRP this cycle is in the air
  s.left_foot.reset();
  s.right_foot.reset();
  for (const auto& f : p.frps) {
    FootForce ff{Eigen::Vector3d(f.centre[0], f.centre[1], f.centre[2]),
                 Eigen::Vector3d(f.force[0], f.force[1], f.force[2])};
    if (f.name == "lf") s.left_foot = ff;
    if (f.name == "rf") s.right_foot = ff;
  }

  // ground truth, every third cycle when enabled
  if (p.vision) {
    if (p.vision->mypos) {
      s.camera_pos = Eigen::Vector3d((*p.vision->mypos)[0], (*p.vision->mypos)[1], (*p.vision->mypos)[2]);
      s.ground_truth_time = s.time;
    }
    if (p.vision->myorien) {
      // myorien is the camera's heading (rcssserver3d, gaitswarm-sim): it turns with the head
      // yaw hj1, about the torso's vertical axis
      s.camera_heading = *p.vision->myorien;
      const int hj1 = type_.joint_index("hj1");
      const double yaw = hj1 >= 0 ? s.joint_angle[static_cast<std::size_t>(hj1)] : 0.0;
      s.heading = std::remainder(*p.vision->myorien - yaw, 2.0 * std::numbers::pi);
    }
  }

  // tilt: the gyro turns the up vector, the accelerometer (which reads -g rotated into the
  // torso frame, plus the body's acceleration) pulls it back slowly
  const double dt = s.cycle > 0 ? std::clamp(s.time - previous_time, 0.0, 0.1) : 0.0;
  const double norm = s.accel.norm();
  if (!have_attitude_) {
    if (norm > 1.0) {
      s.up = s.accel / norm;
      have_attitude_ = true;
    }
  } else {
    if (s.gyro.allFinite()) s.up = (s.up - dt * s.gyro.cross(s.up)).normalized();
    const double gain = std::abs(norm - 9.81) < 4.0 ? std::min(1.0, dt / attitude_time_constant) : 0.0;
    if (gain > 0.0 && norm > 1.0) s.up = ((1.0 - gain) * s.up + gain * s.accel / norm).normalized();
  }
  derive_attitude();
}

void StateEstimator::level_from_accelerometer() {
  const double norm = state_.accel.norm();
  if (norm <= 1.0) return;
  state_.up = state_.accel / norm;
  have_attitude_ = true;
  derive_attitude();
}

void StateEstimator::derive_attitude() {
  RobotState& s = state_;
  s.up_z = s.up.z();
  s.pitch = std::atan2(-s.up.x(), s.up.z());
  s.roll = std::atan2(s.up.y(), s.up.z());
}

Eigen::Matrix3d StateEstimator::levelling() const {
  return Eigen::Quaterniond::FromTwoVectors(state_.up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::optional<double> StateEstimator::torso_height() const {
  if (!state_.camera_pos) return std::nullopt;
  return state_.camera_pos->z() - head_offset_ * state_.up_z;
}

std::optional<Eigen::Vector2d> StateEstimator::torso_xy() const {
  if (!state_.camera_pos) return std::nullopt;
  // the torso's z axis in the levelled frame, turned to the world by the heading
  const Eigen::Vector3d axis = levelling() * Eigen::Vector3d::UnitZ();
  const double yaw = state_.heading.value_or(0.0);
  const Eigen::Vector2d horizontal = Eigen::Rotation2Dd(yaw) * axis.head<2>();
  return Eigen::Vector2d(state_.camera_pos->x(), state_.camera_pos->y()) - head_offset_ * horizontal;
}

bool StateEstimator::fallen() const {
  if (state_.up_z < 0.6) return true;
  const auto h = torso_height();
  return h && *h < 0.25;
}

std::optional<Eigen::Vector3d> measured_zmp(const std::optional<FootForce>& left, const Eigen::Matrix3d& left_rot,
                                            const Eigen::Vector3d& left_pos, const std::optional<FootForce>& right,
                                            const Eigen::Matrix3d& right_rot, const Eigen::Vector3d& right_pos) {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double total = 0.0;
  auto add = [&](const std::optional<FootForce>& f, const Eigen::Matrix3d& rot, const Eigen::Vector3d& pos) {
    if (!f) return;
    const Eigen::Vector3d force = rot * f->force;
    if (force.z() <= 0.0) return;
    moment += force.z() * (pos + rot * f->centre);
    total += force.z();
  };
  add(left, left_rot, left_pos);
  add(right, right_rot, right_pos);
  if (total < 1.0) return std::nullopt;
  return moment / total;
}

}  // namespace gs::agent::runtime
