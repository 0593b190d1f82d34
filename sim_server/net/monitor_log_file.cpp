#include "sim_server/net/monitor_log_file.hpp"

#include <stdexcept>

#include "proto/monitor_messages.hpp"
#include "sim_server/net/monitor_view.hpp"

namespace gs::sim::net {

MonitorLogFile::MonitorLogFile(const std::string& path) : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error("--monitor-log: cannot write " + path);
}

bool MonitorLogFile::write(const physics::World& world, const physics::SimModel& model, const game::GameState& game,
                           const std::array<std::string, 2>& team_names, double now, std::uint64_t robots_version) {
  // the same message a monitor gets, full or an update by the real server's rule
  const bool full = schedule_.full_line(now, robots_version);
  const proto::MonitorMessage m =
      full ? monitor_full_state(world, model, game, team_names) : monitor_update(world, model, game, team_names);
  out_ << proto::format_monitor_message(m) << std::endl;
  if (!out_) return false;
  ++lines_;
  return true;
}

}  // namespace gs::sim::net
