// gaitswarm-sim's --monitor-log: the monitor stream written to a file as rcssserver3d writes its
// sparkmonitor.log (proto/monitor_log.hpp): one message per line every few cycles, a full state
// first, when robots joined or left and every 3 s, an update of every transform otherwise.
#pragma once

#include <array>
#include <cstdint>
#include <fstream>
#include <string>

#include "proto/monitor_log.hpp"
#include "sim_server/game/play_mode.hpp"
#include "sim_server/physics/world.hpp"

namespace gs::sim::net {

class MonitorLogFile {
 public:
  /// Creates (or truncates) `path`. Throws std::runtime_error naming it when it cannot.
  explicit MonitorLogFile(const std::string& path);

  /// Writes the line of simulation time `now` (s); `robots_version` changes whenever robots
  /// join or leave. Each line is flushed, as the real server's (std::endl). Returns false when
  /// the file could not be written (e.g. the disk is full).
  [[nodiscard]] bool write(const physics::World& world, const physics::SimModel& model, const game::GameState& game,
             const std::array<std::string, 2>& team_names, double now, std::uint64_t robots_version);

  /// Lines written so far.
  [[nodiscard]] std::uint64_t lines() const { return lines_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
  proto::LogSchedule schedule_;
  std::uint64_t lines_ = 0;
};

}  // namespace gs::sim::net
