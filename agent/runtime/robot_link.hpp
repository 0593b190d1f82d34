// What a walk needs of a robot's connection and of the trainer, one cycle at a time: the
// interfaces the walk driver and the placement are written against. AgentSession and Trainer
// implement them over the network; a test implements them with a scripted robot (no server).
#pragma once

#include <vector>

#include "agent/runtime/robot_state.hpp"
#include "common/robot_model.hpp"
#include "proto/agent_messages.hpp"
#include "proto/monitor_messages.hpp"

namespace gs::agent::runtime {

/// One robot, cycle by cycle: the state built from its perceptions, and one reply per cycle.
class RobotLink {
 public:
  virtual ~RobotLink() = default;
  /// The state built from every perception so far.
  [[nodiscard]] virtual const RobotState& state() const = 0;
  [[nodiscard]] virtual const StateEstimator& estimator() const = 0;
  /// The estimator, to re-level its attitude after a placement or to nudge its next GYR.
  [[nodiscard]] virtual StateEstimator& estimator() = 0;
  [[nodiscard]] virtual const model::RobotType& robot_type() const = 0;
  /// The uniform number asked for when joining (0: the server picks one and says it later).
  [[nodiscard]] virtual int requested_unum() const = 0;
  /// Number of perceptions received.
  [[nodiscard]] virtual long cycles() const = 0;
  /// Sends this cycle's reply and waits for the next perception (net::NetError when lost).
  virtual void step(const std::vector<proto::Command>& commands) = 0;
  virtual void step(const std::vector<proto::HingeCommand>& hinges) = 0;
};

/// The trainer's side of a server (the monitor port): places robots.
class TrainerLink {
 public:
  virtual ~TrainerLink() = default;
  /// Whether the server takes gaitswarm-sim's `(agent ... (reset X Y ROT))`.
  [[nodiscard]] virtual bool supports_reset() const = 0;
  /// Sends trainer commands in one message.
  virtual void send(const std::vector<proto::TrainerCommand>& commands) = 0;
  /// Reads and discards what the server streamed since; returns how many messages.
  virtual int drain() = 0;
};

}  // namespace gs::agent::runtime
