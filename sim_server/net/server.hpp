// The network half of gaitswarm-sim: the rcssserver3d agent port (3100) and monitor/trainer
// port (3200) over Asio, on one thread with the physics and the game (sim_server/game/): the
// sessions, their input and abuse limits, and the cycle scheduler.
//
// Agent port: length-prefixed S-expressions. `(scene ...)` creates the robot and is answered
// with a first perception; `(init (unum N)(teamname X))` places it in a team (the first team
// name plays left, the second right; unum 0 takes the next free number); `(beam x y a)`, hinge
// effectors and `(say ...)` act as on the real server; `(syn)` ends the agent's cycle.
// Each cycle every robot's agent gets time, GS, GYR, ACC, HJ, FRP and (every third cycle) See.
//
// Sync mode: the world steps once every agent with a robot has sent `(syn)` for the cycle.
// An agent silent for sync_timeout is warned about and the world steps without it; silent for a
// second timeout in a row, it is dropped. (The real server waits forever for a silent agent.)
// Real-time mode: one cycle every 20 ms of wall time.
//
// Monitor port: each monitor gets the full state when it connects, then an update every
// `monitor_interval` cycles (a full state again when the set of robots changed or it sent
// `(reqfullstate)`). Trainer commands as the real server takes them, plus one of ours:
// `(agent (unum N) (team Left) (reset X Y ROT))` puts the robot back standing at (X, Y), all
// joints at zero angle and velocity, facing ROT degrees (the monitor's convention: 0 faces +y).
//
// With monitor_log set, the stream is also written to that file as rcssserver3d's
// sparkmonitor.log (monitor_log_file.hpp), one line every monitor_log_interval cycles.
//
// Bad input costs only its session: a message that does not parse is skipped (and logged with
// the peer and the reason), an unknown effector is skipped, a framing error, a half frame that
// stalls, a peer that floods (more than max_messages_per_cycle in one cycle) or does not read
// closes that session. The world keeps stepping for the others.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <spdlog/logger.h>
#include <string>

#include "common/net/asio.hpp"
#include "common/net/framed_session.hpp"
#include "proto/monitor_messages.hpp"
#include "sim_server/game/game.hpp"
#include "sim_server/net/monitor_log_file.hpp"
#include "sim_server/physics/world.hpp"

namespace gs::sim::net {

/// The server's settings (what gaitswarm-sim's flags set).
struct ServerOptions {
  std::string bind = "127.0.0.1";         ///< listen address of both ports
  unsigned short agent_port = 3100;       ///< 0: any free port (read back with agent_port())
  unsigned short monitor_port = 3200;
  bool sync = false;                      ///< rcssserver3d's default is real-time
  std::chrono::milliseconds sync_timeout{2000};
  int monitor_interval = 1;               ///< a monitor update every this many cycles
  int max_messages_per_cycle = 64;        ///< more from one peer within one cycle is a flood
  std::size_t max_frame = 256 * 1024;     ///< largest message accepted, bytes
  std::chrono::milliseconds stall_timeout{3000};  ///< a frame begun must complete within this
  int max_agents = 44;
  std::string monitor_log;                ///< when set, the monitor stream is written there (--monitor-log)
  int monitor_log_interval = 10;          ///< cycles between two log lines ($monitorLoggerStep 0.2 s)

  /// Throws std::invalid_argument naming the option when a value is out of range.
  void validate() const;
};

/// Counters for logs and tests.
struct ServerStats {
  std::uint64_t cycles = 0;
  std::uint64_t agents_connected = 0;   ///< ever
  std::uint64_t agents_dropped = 0;     ///< closed by us (timeout, bad input, flood)
  std::uint64_t bad_messages = 0;       ///< skipped messages and commands
  std::uint64_t sync_timeouts = 0;      ///< cycles stepped without some agent's syn
  double step_seconds = 0.0;            ///< wall time inside the physics step
  double cycle_seconds = 0.0;           ///< wall time of whole cycles (step, perceptions, monitors)
  std::size_t agents = 0;               ///< now
  std::size_t monitors = 0;             ///< now
};

/// The server. Construct, start(), run the io_context; stop() or killsim ends it.
class Server {
 public:
  /// Binds both ports (throws std::runtime_error naming the address when it cannot) and builds
  /// the world. `model` must outlive the server.
  Server(gs::net::asio::io_context& io, const physics::SimModel& model, const physics::WorldOptions& world_options,
         const ServerOptions& options, std::shared_ptr<spdlog::logger> log);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Starts accepting (and, in real-time mode, the cycle clock).
  void start();
  /// Closes every session and both ports; the io_context then runs out of work.
  void stop();

  /// Called when a trainer sends (killsim); the default stops the server.
  void on_killsim(std::function<void()> handler) { on_killsim_ = std::move(handler); }

  [[nodiscard]] unsigned short agent_port() const;
  [[nodiscard]] unsigned short monitor_port() const;
  [[nodiscard]] const ServerStats& stats() const { return stats_; }
  [[nodiscard]] const physics::World& world() const { return world_; }

 private:
  struct Agent;
  struct Monitor;

  void accept_agent();
  void accept_monitor();
  void on_agent_message(std::uint64_t id, std::string_view text);
  void on_monitor_message(std::uint64_t id, std::string_view text);
  void drop_agent(std::uint64_t id, const std::string& reason);
  void warn_agent(std::uint64_t id, Agent& agent, const std::string& what);
  void maybe_step();
  void run_cycle();
  void arm_sync_timer();
  void schedule_sync_check(std::chrono::steady_clock::time_point at);
  void on_sync_timeout();
  void arm_realtime_timer();
  void send_perception(Agent& agent);
  void send_monitors();
  void write_monitor_log();
  void send_hears();

  gs::net::asio::io_context& io_;
  bool cycle_posted_ = false;  // a sync-mode cycle is queued (see maybe_step)
  [[nodiscard]] bool world_waits_for_others(const Agent& self) const;
  const physics::SimModel& model_;
  ServerOptions options_;
  std::shared_ptr<spdlog::logger> log_;
  physics::World world_;
  game::Game game_;
  gs::net::tcp::acceptor agent_acceptor_;
  gs::net::tcp::acceptor monitor_acceptor_;
  gs::net::asio::steady_timer sync_timer_;
  gs::net::asio::steady_timer realtime_timer_;
  std::map<std::uint64_t, std::unique_ptr<Agent>> agents_;
  std::map<std::uint64_t, std::unique_ptr<Monitor>> monitors_;
  struct TrainerOrder {
    std::uint64_t monitor;
    proto::TrainerCommand command;
  };
  std::vector<TrainerOrder> trainer_incoming_;  // received since the last cycle
  std::vector<TrainerOrder> trainer_due_;       // applied at the start of the next cycle
  void apply_trainer(std::uint64_t monitor, const proto::TrainerCommand& command);
  std::uint64_t next_id_ = 1;
  std::uint64_t robots_version_ = 0;  // bumped when robots join or leave (monitors need a full state)
  ServerStats stats_;
  bool stopped_ = false;
  bool sync_timer_armed_ = false;
  std::chrono::steady_clock::time_point wait_started_{};  // of the current wait for (syn)s
  std::function<void()> on_killsim_;
  std::unique_ptr<MonitorLogFile> monitor_log_;
};

}  // namespace gs::sim::net
