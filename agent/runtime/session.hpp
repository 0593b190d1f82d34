// One NAO's connection to an rcssserver3d-compatible server (gaitswarm-sim or the real one):
// scene, init, then one perception in and one reply out per cycle, ending with (syn) in sync
// mode. Every wait has a deadline; a lost or silent server ends the session with a NetError.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "agent/runtime/robot_link.hpp"
#include "agent/runtime/robot_state.hpp"
#include "common/net/blocking_client.hpp"
#include "common/robot_model.hpp"
#include "proto/agent_messages.hpp"

namespace gs::agent::runtime {

/// Where and as whom to connect.
struct SessionOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 3100;
  int robot_type = 0;            ///< 0-4; type 0 uses nao.rsg, the others nao_hetero.rsg T
  std::string team = "gaitswarm";
  int unum = 0;                  ///< 0: the next free number
  bool sync = true;              ///< end each reply with (syn)
  std::chrono::milliseconds connect_timeout{3000};
  std::chrono::milliseconds first_perception_timeout{10000};  ///< the real server may take seconds
  std::chrono::milliseconds cycle_timeout{3000};               ///< later perceptions

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// What a server sent that the agent worked around, for a log line (AgentSession::notes).
struct ServerNotes {
  long skipped_items = 0;     ///< perceptor items dropped for an unusable value (proto::Perception::skipped)
  std::string first_skipped;  ///< the first one's reason
  long clock_irregular = 0;   ///< steps of `now` off the 20 ms grid (RobotState::clock_irregular)
  double server_time = 0.0;   ///< the latest `now`, s
};

/// The session of one robot.
class AgentSession final : public RobotLink {
 public:
  /// Connects, creates the robot and joins the team: sends scene, waits for the first
  /// perception, sends init (and syn), waits for the next one. Throws NetError or
  /// std::runtime_error (a perception that does not parse) with the reason.
  explicit AgentSession(const SessionOptions& options);

  /// Sends `commands` (and (syn) in sync mode) as this cycle's reply, then waits for the next
  /// perception and folds it into the state. Throws NetError when the server is gone or silent.
  void step(const std::vector<proto::Command>& commands) override;

  /// Like step with hinge commands only.
  void step(const std::vector<proto::HingeCommand>& hinges) override;

  /// The latest perception and the state built from all of them.
  [[nodiscard]] const proto::Perception& perception() const { return perception_; }
  [[nodiscard]] const RobotState& state() const override { return estimator_.state(); }
  [[nodiscard]] const StateEstimator& estimator() const override { return estimator_; }
  [[nodiscard]] const model::RobotType& robot_type() const override { return type_; }
  [[nodiscard]] int requested_unum() const override { return options_.unum; }
  [[nodiscard]] const SessionOptions& options() const { return options_; }
  /// The state estimator, to re-level its attitude after a placement (see StateEstimator).
  [[nodiscard]] StateEstimator& estimator() override { return estimator_; }
  /// Number of perceptions received.
  [[nodiscard]] long cycles() const override { return cycles_; }
  /// Perceptor items dropped so far because a value was unusable (a `nan` in a See line, ...:
  /// proto::Perception::skipped) with the first one's reason, and the clock's odd steps.
  [[nodiscard]] ServerNotes notes() const {
    return {skipped_, first_skipped_, estimator_.state().clock_irregular, estimator_.state().server_time};
  }

  /// Closes the connection.
  void close() { client_.close(); }

 private:
  void receive(std::chrono::milliseconds timeout);
  void finish_cycle();  // appends (syn) in sync mode, sends out_, waits for the next perception

  SessionOptions options_;
  const model::RobotType& type_;
  net::BlockingClient client_;
  proto::Perception perception_;
  proto::SexpTree scratch_;
  StateEstimator estimator_;
  std::string out_;
  long cycles_ = 0;
  long skipped_ = 0;
  std::string first_skipped_;
};

}  // namespace gs::agent::runtime
