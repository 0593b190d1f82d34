// Say and hear: what agents say reaches every robot with the perception two cycles later, as
// on the real server (SayEffector, SoccerRuleAspect::Broadcast, HearPerceptor): the speaker
// hears itself as `self`, every other robot hears the direction the voice came from.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "proto/agent_messages.hpp"
#include "sim_server/physics/world.hpp"

namespace gs::sim::game {

/// Something said: by whom, for which team (the name the hears carry) and what.
struct Said {
  physics::RobotId speaker = 0;
  std::string team;
  std::string message;
};

/// The direction (rad, in (-pi, pi], positive to the left) in which a listener whose camera is at
/// `listener` (world, m) and whose torso is turned by `torso_rot` (body to world; the model's
/// forward axis is +y) hears a speaker whose camera is at `speaker`: the horizontal bearing
/// relative to the torso's heading.
[[nodiscard]] double hear_direction(const Eigen::Vector3d& listener, const Eigen::Matrix3d& torso_rot,
                                    const Eigen::Vector3d& speaker);

/// The messages of the cycles in flight. Said in reply to perception k (before cycle k + 1),
/// a message is heard in perception k + 2.
class Radio {
 public:
  /// `speaker` says `message` for team `team` in the current cycle.
  void say(physics::RobotId speaker, std::string team, std::string message);
  /// A cycle has been stepped: what was said before the last cycle is heard now, what was said
  /// since is due with the next cycle.
  void next_cycle();
  /// Appends to `out` what robot `listener` hears now, in the order said: (hear TEAM TIME self
  /// MESSAGE) for its own messages and (hear TEAM TIME DIRECTION MESSAGE) for the others' (see
  /// hear_direction); a speaker no longer in `world` is not heard. `time` is the game time, s.
  void hears(const physics::World& world, physics::RobotId listener, double time, std::vector<proto::Hear>& out) const;

 private:
  std::vector<Said> said_;   // in the current cycle
  std::vector<Said> due_;    // heard after the next cycle
  std::vector<Said> heard_;  // heard now
};

}  // namespace gs::sim::game
