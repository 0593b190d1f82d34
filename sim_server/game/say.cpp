#include "sim_server/game/say.hpp"

#include <cmath>
#include <numbers>
#include <utility>

namespace gs::sim::game {

double hear_direction(const Eigen::Vector3d& listener, const Eigen::Matrix3d& torso_rot, const Eigen::Vector3d& speaker) {
  // the torso's heading: its forward axis is the model's +y
  const Eigen::Vector3d forward = torso_rot * Eigen::Vector3d::UnitY();
  const double heading = std::atan2(forward.y(), forward.x());
  // the bearing of the speaker, relative to it
  const double a = std::atan2(speaker.y() - listener.y(), speaker.x() - listener.x()) - heading;
  return std::remainder(a, 2.0 * std::numbers::pi);
}

void Radio::say(physics::RobotId speaker, std::string team, std::string message) {
  said_.push_back({speaker, std::move(team), std::move(message)});
}

void Radio::next_cycle() {
  heard_ = std::exchange(due_, std::move(said_));
  said_.clear();
}

void Radio::hears(const physics::World& world, physics::RobotId listener, double time, std::vector<proto::Hear>& out) const {
  if (heard_.empty()) return;
  const Eigen::Vector3d here = world.camera_position(listener);
  const Eigen::Matrix3d torso = world.body_state(listener, 0).rot;
  for (const Said& s : heard_) {
    proto::Hear h;
    h.team = s.team;
    h.time = time;
    h.message = s.message;
    if (s.speaker == listener) {
      h.self = true;
    } else if (world.has_robot(s.speaker)) {
      h.direction = hear_direction(here, torso, world.camera_position(s.speaker));
    } else {
      continue;
    }
    out.push_back(std::move(h));
  }
}

}  // namespace gs::sim::game
