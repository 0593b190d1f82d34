// An agent's recording of the server it walks on (gaitswarm-agent trial|goto --monitor-log): a
// monitor connection of its own to the server's monitor port, read once per cycle of the robot,
// and a line written to a file every few cycles as rcssserver3d writes sparkmonitor.log
// (proto/monitor_log.hpp), so that a trial on either server can be watched again
// (gaitswarm-view --log, RoboViz). It wraps the robot's link: the trial or goto walks through
// it as through the session, and each step also reads the monitor stream. A line holds the
// newest state that had come when the robot's cycle ended (that cycle's or, when its monitor
// message was still on the way, the one before), as a full state or an update of every
// transform, whatever the server streams (the real server's updates carry only what changed).
#pragma once

#include <chrono>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "agent/runtime/robot_link.hpp"
#include "common/net/blocking_client.hpp"
#include "proto/monitor_log.hpp"

namespace gs::agent::runtime {

/// Where to record and how often.
struct RecorderOptions {
  std::string host = "127.0.0.1";
  unsigned short monitor_port = 3200;
  std::string path;                           ///< the log file (created or truncated)
  int interval_cycles = 10;                   ///< cycles between two lines ($monitorLoggerStep 0.2 s)
  std::chrono::milliseconds connect_timeout{3000};

  /// Throws std::invalid_argument naming the flag when a value is out of range.
  void validate() const;
};

class MonitorRecorder final : public RobotLink {
 public:
  /// Connects to the monitor port and creates the file. Throws net::NetError naming the address,
  /// std::runtime_error naming the file.
  MonitorRecorder(RobotLink& robot, const RecorderOptions& options);

  [[nodiscard]] const RobotState& state() const override { return robot_.state(); }
  [[nodiscard]] const StateEstimator& estimator() const override { return robot_.estimator(); }
  [[nodiscard]] StateEstimator& estimator() override { return robot_.estimator(); }
  [[nodiscard]] const model::RobotType& robot_type() const override { return robot_.robot_type(); }
  [[nodiscard]] int requested_unum() const override { return robot_.requested_unum(); }
  [[nodiscard]] long cycles() const override { return robot_.cycles(); }
  /// The robot's step, then the monitor messages that came meanwhile, and a line when one is due.
  void step(const std::vector<proto::Command>& commands) override;
  void step(const std::vector<proto::HingeCommand>& hinges) override;

  /// Lines written so far.
  [[nodiscard]] std::uint64_t lines() const { return lines_; }
  /// Monitor messages that did not parse or fit (skipped), and the first one's reason.
  [[nodiscard]] std::uint64_t skipped() const { return skipped_; }
  [[nodiscard]] const std::string& first_error() const { return first_error_; }

 private:
  void record();

  RobotLink& robot_;
  RecorderOptions options_;
  net::BlockingClient monitor_;
  std::ofstream out_;
  proto::StreamLog log_;
  long cycles_ = 0;
  std::uint64_t lines_ = 0;
  std::uint64_t skipped_ = 0;
  std::string first_error_;
};

}  // namespace gs::agent::runtime
