#include "agent/runtime/monitor_recorder.hpp"

#include <stdexcept>

namespace gs::agent::runtime {

namespace {
constexpr double kCycle = 0.02;  // s
}

void RecorderOptions::validate() const {
  if (path.empty()) throw std::invalid_argument("--monitor-log: no file given");
  if (interval_cycles < 1 || interval_cycles > 100000)
    throw std::invalid_argument("--monitor-log-step: " + std::to_string(interval_cycles) +
                                " cycles between lines must be in 1..100000");
}

MonitorRecorder::MonitorRecorder(RobotLink& robot, const RecorderOptions& options)
    : robot_(robot),
      options_((options.validate(), options)),
      monitor_(options_.host, options_.monitor_port, options_.connect_timeout),
      out_(options_.path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error("--monitor-log: cannot write " + options_.path);
}

void MonitorRecorder::step(const std::vector<proto::Command>& commands) {
  robot_.step(commands);
  record();
}

void MonitorRecorder::step(const std::vector<proto::HingeCommand>& hinges) {
  robot_.step(hinges);
  record();
}

void MonitorRecorder::record() {
  // what the server streamed since the last cycle (a monitor that never reads fills its queue)
  while (auto text = monitor_.try_receive(std::chrono::milliseconds(0))) {
    if (auto e = log_.feed(*text)) {
      if (skipped_++ == 0) first_error_ = e->message();
    }
  }
  // a line every interval_cycles cycles of the robot, at its simulation time since recording began
  if (++cycles_ % options_.interval_cycles != 0 || !log_.ready()) return;
  out_ << log_.line(static_cast<double>(cycles_) * kCycle) << '\n';
  if (!out_) throw std::runtime_error("--monitor-log: writing " + options_.path + " failed");
  ++lines_;
}

}  // namespace gs::agent::runtime
