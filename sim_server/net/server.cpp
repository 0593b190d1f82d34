#include "sim_server/net/server.hpp"

#include <algorithm>
#include <spdlog/fmt/fmt.h>
#include <stdexcept>

#include "proto/agent_messages.hpp"
#include "proto/monitor_messages.hpp"
#include "sim_server/net/monitor_view.hpp"
#include "sim_server/net/perception_message.hpp"

namespace gs::sim::net {

namespace asio = gs::net::asio;
using tcp = gs::net::tcp;

constexpr auto kCycle = std::chrono::milliseconds(20);
// a new robot's first perception follows the second cycle after its creation, as on the real
// server (whose first cycles of a new agent do not wait for it): it has fallen two steps then,
// and its first See is in it
constexpr int kCyclesToFirstPerception = 2;

// ---- per-peer state ------------------------------------------------------------------------

struct Server::Agent {
  std::shared_ptr<gs::net::FramedSession> session;
  std::optional<physics::RobotId> robot;
  int type = 0;
  std::optional<Identity> identity;  // after init (the game's Teams hold it too)
  bool synced = false;               // sent (syn) for this cycle
  int joining = 0;                   // cycles until the new robot's first perception (not waited for)
  int missed = 0;                    // sync deadlines missed in a row
  int messages_this_cycle = 0;
  int warnings = 0;                  // logged about this agent (capped, see warn_agent)
  std::vector<proto::Hear> hears;    // to deliver with the next perception
  std::string out;                   // reused buffer
  proto::Perception wire;            // reused by send_perception: no allocation once sizes settle
  PerceptionSpare wire_spare;        // a See's memory between two Sees
};

struct Server::Monitor {
  std::shared_ptr<gs::net::FramedSession> session;
  std::uint64_t robots_version = ~std::uint64_t{0};  // of the last full state it got
  bool full_next = true;
  int messages_this_cycle = 0;
};

// ---- options ----------------------------------------------------------------------------------

void ServerOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (sync_timeout.count() < 10 || sync_timeout.count() > 600000)
    bad("--sync-timeout-ms " + std::to_string(sync_timeout.count()) + " must be in 10..600000");
  if (monitor_interval < 1 || monitor_interval > 1000)
    bad("monitor interval " + std::to_string(monitor_interval) + " must be in 1..1000");
  if (max_messages_per_cycle < 2) bad("max messages per cycle must be at least 2");
  if (max_frame < 1024) bad("max frame must be at least 1024 bytes");
  if (monitor_log_interval < 1 || monitor_log_interval > 100000)
    bad("--monitor-log-step: " + std::to_string(monitor_log_interval) + " cycles between log lines must be in 1..100000");
  if (max_agents < 1 || max_agents > 1000) bad("max agents " + std::to_string(max_agents) + " must be in 1..1000");
  if (agent_port != 0 && agent_port == monitor_port)
    bad("agent port and monitor port are both " + std::to_string(agent_port));
}

// ---- setup ------------------------------------------------------------------------------------

namespace {

const ServerOptions& validated(const ServerOptions& o) {
  o.validate();
  return o;
}

// the robot type a scene asks for: nao.rsg is type 0, nao_hetero.rsg T is type T
std::optional<int> scene_type(const proto::SceneCommand& scene) {
  const std::string& p = scene.rsg_path;
  if (p.find("nao_hetero") != std::string::npos) {
    const int t = scene.robot_type.value_or(0);
    if (t < 0 || t > 4) return std::nullopt;
    return t;
  }
  if (p.find("nao") != std::string::npos) return scene.robot_type.value_or(0) == 0 ? std::optional<int>(0) : std::nullopt;
  return std::nullopt;
}

}  // namespace

Server::Server(asio::io_context& io, const physics::SimModel& model, const physics::WorldOptions& world_options,
               const ServerOptions& options, std::shared_ptr<spdlog::logger> log)
    : io_(io),
      model_(model),
      options_(validated(options)),
      log_(std::move(log)),
      world_(model, world_options),
      game_(model),
      agent_acceptor_(gs::net::listen_on(io, options_.bind, options_.agent_port)),
      monitor_acceptor_(gs::net::listen_on(io, options_.bind, options_.monitor_port)),
      sync_timer_(io),
      realtime_timer_(io) {
  on_killsim_ = [this] { stop(); };
  if (!options_.monitor_log.empty()) monitor_log_ = std::make_unique<MonitorLogFile>(options_.monitor_log);
}

Server::~Server() = default;

unsigned short Server::agent_port() const { return agent_acceptor_.local_endpoint().port(); }
unsigned short Server::monitor_port() const { return monitor_acceptor_.local_endpoint().port(); }

void Server::start() {
  log_->info("listening on {}:{} (agents) and {}:{} (monitors), {} mode", options_.bind, agent_port(), options_.bind,
             monitor_port(), options_.sync ? "sync" : "real-time");
  accept_agent();
  accept_monitor();
  if (!options_.sync) arm_realtime_timer();
}

void Server::stop() {
  if (stopped_) return;
  stopped_ = true;
  boost::system::error_code ignored;
  agent_acceptor_.close(ignored);
  monitor_acceptor_.close(ignored);
  sync_timer_.cancel();
  realtime_timer_.cancel();
  // close sessions outside the iteration: their close handlers erase them
  std::vector<std::shared_ptr<gs::net::FramedSession>> sessions;
  for (auto& [id, a] : agents_) sessions.push_back(a->session);
  for (auto& [id, m] : monitors_) sessions.push_back(m->session);
  for (auto& s : sessions) s->close("server stopping");
  if (monitor_log_) log_->info("monitor log {}: {} lines", monitor_log_->path(), monitor_log_->lines());
  log_->info("stopped after {} cycles", stats_.cycles);
}

// ---- agents -----------------------------------------------------------------------------------

void Server::accept_agent() {
  agent_acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec || stopped_) return;
    const std::uint64_t id = next_id_++;
    if (agents_.size() >= static_cast<std::size_t>(options_.max_agents)) {
      log_->warn("refusing an agent: already {} agents (the limit)", agents_.size());
      boost::system::error_code ignored;
      socket.close(ignored);
      accept_agent();
      return;
    }
    auto agent = std::make_unique<Agent>();
    agent->session = std::make_shared<gs::net::FramedSession>(
        std::move(socket), gs::net::SessionLimits{options_.max_frame, 16u << 20, options_.stall_timeout});
    agent->session->on_frame([this, id](std::string_view text) { on_agent_message(id, text); });
    agent->session->on_close([this, id](const std::string& reason) {
      auto it = agents_.find(id);
      if (it == agents_.end()) return;
      log_->info("agent {} ({}) left: {}", id, it->second->session->peer(), reason);
      if (it->second->robot) {
        game_.leave(*it->second->robot);
        world_.remove_robot(*it->second->robot);
        ++robots_version_;
      }
      agents_.erase(it);
      stats_.agents = agents_.size();
      maybe_step();
    });
    log_->info("agent {} connected from {}", id, agent->session->peer());
    auto session = agent->session;
    agents_.emplace(id, std::move(agent));
    stats_.agents = agents_.size();
    ++stats_.agents_connected;
    session->start();
    accept_agent();
  });
}

void Server::warn_agent(std::uint64_t id, Agent& agent, const std::string& what) {
  // a misbehaving peer must not flood the log: the first few warnings, then one line
  constexpr int kMaxWarnings = 10;
  if (agent.warnings < kMaxWarnings)
    log_->warn("agent {} ({}): {}", id, agent.session->peer(), what);
  else if (agent.warnings == kMaxWarnings)
    log_->warn("agent {} ({}): further warnings about this agent are not logged", id, agent.session->peer());
  ++agent.warnings;
}

void Server::drop_agent(std::uint64_t id, const std::string& reason) {
  auto it = agents_.find(id);
  if (it == agents_.end()) return;
  log_->warn("dropping agent {} ({}): {}", id, it->second->session->peer(), reason);
  ++stats_.agents_dropped;
  it->second->session->close(reason);  // the close handler removes it
}

void Server::on_agent_message(std::uint64_t id, std::string_view text) {
  auto it = agents_.find(id);
  if (it == agents_.end()) return;
  Agent& agent = *it->second;
  if (++agent.messages_this_cycle > options_.max_messages_per_cycle) {
    drop_agent(id, "flooding: more than " + std::to_string(options_.max_messages_per_cycle) + " messages in one cycle");
    return;
  }
  auto parsed = proto::parse_commands(text);
  if (!parsed) {
    ++stats_.bad_messages;
    warn_agent(id, agent, fmt::format("skipped a message that does not parse: {}", parsed.error().message()));
    return;
  }

  // a (syn) in the message of a scene is spent on the robot's creation: the first cycles of a
  // new agent do not wait for it (so `(scene ...)(syn)` gets one perception, not two)
  bool synced = false;
  bool created = false;
  for (const auto& command : parsed.value()) {
    if (const auto* scene = std::get_if<proto::SceneCommand>(&command)) {
      if (agent.robot) {
        warn_agent(id, agent, "a second scene is ignored");
        continue;
      }
      const auto type = scene_type(*scene);
      if (!type) {
        drop_agent(id, "unknown scene '" + scene->rsg_path + "' (robot type " +
                           std::to_string(scene->robot_type.value_or(0)) + ")");
        return;
      }
      agent.type = *type;
      agent.robot = world_.add_robot(*type, physics::Team::left, 0);
      ++robots_version_;
      log_->info("agent {}: robot of type {} created", id, *type);
      // NOTE: while other agents hold a sync-mode world (it waits for their (syn)), the new robot
      // is answered at once instead: the real server would wait too, and a client that connects
      // its agents one after another would then deadlock it
      if (options_.sync && world_waits_for_others(agent)) {
        send_perception(agent);
      } else {
        agent.joining = kCyclesToFirstPerception;
      }
      created = true;
    } else if (const auto* init = std::get_if<proto::InitCommand>(&command)) {
      if (!agent.robot || agent.identity) {
        warn_agent(id, agent, agent.robot ? "init after init is ignored" : "init before scene is ignored");
        continue;
      }
      agent.identity = game_.init(world_, *agent.robot, init->team_name, init->unum);
      if (!agent.identity) {
        drop_agent(id, "cannot join team '" + init->team_name + "' with unum " + std::to_string(init->unum) +
                           " (two teams playing, or the number is taken)");
        return;
      }
      log_->info("agent {}: plays {} number {} for {}", id, agent.identity->team == physics::Team::left ? "left" : "right",
                 agent.identity->unum, init->team_name);
      // its team and number are in the scene's materials, which only a full state carries
      ++robots_version_;
    } else if (const auto* beam = std::get_if<proto::BeamCommand>(&command)) {
      if (agent.robot && agent.identity) world_.beam(*agent.robot, beam->x, beam->y, beam->angle);
    } else if (const auto* hinge = std::get_if<proto::HingeCommand>(&command)) {
      if (!agent.robot || !world_.set_effector(*agent.robot, hinge->name, hinge->velocity)) {
        ++stats_.bad_messages;
        warn_agent(id, agent, agent.robot ? fmt::format("unknown effector '{}' skipped", hinge->name)
                                          : fmt::format("effector '{}' before scene skipped", hinge->name));
      }
    } else if (std::holds_alternative<proto::SynCommand>(command)) {
      synced = true;
    } else if (const auto* say = std::get_if<proto::SayCommand>(&command)) {
      if (agent.robot) game_.say(*agent.robot, say->message);
    } else if (const auto* unknown = std::get_if<proto::UnknownCommand>(&command)) {
      ++stats_.bad_messages;
      warn_agent(id, agent, fmt::format("unknown command skipped: {}", gs::proto::print_sexp(unknown->tree)));
    }
  }
  if (synced && !created) {
    agent.synced = true;
    agent.missed = 0;
  }
  if (synced || created) maybe_step();
}

// ---- the cycle --------------------------------------------------------------------------------

bool Server::world_waits_for_others(const Agent& self) const {
  for (const auto& [id, a] : agents_)
    if (a.get() != &self && a->robot && !a->synced && a->joining == 0) return true;
  return false;
}

void Server::maybe_step() {
  // a cycle runs once every robot's agent has sent (syn); joining robots are not waited for, so
  // a lone new robot gets its first cycles at once
  // NOTE: the cycle runs from the handler queue, after the messages that arrived with the last
  // (syn): a trainer command sent before an agent's reply is then in this cycle's window, as on
  // the real server, whichever socket the reactor reports first
  if (!options_.sync || cycle_posted_) return;
  auto ready = [this] {
    bool any = false;
    for (const auto& [id, a] : agents_) {
      if (!a->robot) continue;
      if (!a->synced && a->joining == 0) return false;
      any = true;
    }
    return any;
  };
  if (!ready()) return;
  cycle_posted_ = true;
  asio::post(io_, [this, ready] {
    cycle_posted_ = false;
    while (!stopped_ && ready()) run_cycle();
  });
}

void Server::run_cycle() {
  // trainer commands of the cycle before last, then those of the last cycle wait a cycle: a
  // command sent after perception k shows in perception k + 2 whichever socket is read first,
  // as on the real server (e.g. (playMode PlayOn) and the game clock)
  for (const auto& order : trainer_due_) apply_trainer(order.monitor, order.command);
  trainer_due_.swap(trainer_incoming_);
  trainer_incoming_.clear();
  // the game's rules before the step (the ball before kick-off, beams, the clock)
  const bool robots = std::any_of(agents_.begin(), agents_.end(), [](const auto& a) { return a.second->robot.has_value(); });
  game_.before_step(world_, robots);

  const auto t0 = std::chrono::steady_clock::now();
  world_.step();
  const auto t1 = std::chrono::steady_clock::now();
  ++stats_.cycles;
  game_.after_step();
  send_hears();
  for (auto& [id, a] : agents_) {
    a->messages_this_cycle = 0;
    if (!a->robot) continue;
    a->synced = false;
    if (a->joining > 0 && --a->joining > 0) continue;  // its first perception is not due yet
    send_perception(*a);
  }
  for (auto& [id, m] : monitors_) m->messages_this_cycle = 0;
  if (stats_.cycles % static_cast<std::uint64_t>(options_.monitor_interval) == 0) send_monitors();
  if (monitor_log_ && stats_.cycles % static_cast<std::uint64_t>(options_.monitor_log_interval) == 0) write_monitor_log();
  if (options_.sync) arm_sync_timer();
  stats_.step_seconds += std::chrono::duration<double>(t1 - t0).count();
  stats_.cycle_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Server::arm_sync_timer() {
  // a wait for (syn)s begins. One timer serves many cycles (re-arming it every cycle would cost
  // a system call per cycle): when it fires before the current wait's deadline, it sleeps again
  wait_started_ = std::chrono::steady_clock::now();
  if (!sync_timer_armed_) schedule_sync_check(wait_started_ + options_.sync_timeout);
}

void Server::schedule_sync_check(std::chrono::steady_clock::time_point at) {
  sync_timer_armed_ = true;
  sync_timer_.expires_at(at);
  sync_timer_.async_wait([this](const boost::system::error_code& ec) {
    sync_timer_armed_ = false;
    if (ec || stopped_) return;
    const auto deadline = wait_started_ + options_.sync_timeout;
    if (std::chrono::steady_clock::now() < deadline) {
      schedule_sync_check(deadline);  // cycles went on meanwhile
      return;
    }
    on_sync_timeout();  // a cycle it runs arms the timer again
  });
}

void Server::on_sync_timeout() {
  std::vector<std::uint64_t> drop;
  bool waiting = false;
  for (auto& [id, a] : agents_) {
    if (!a->robot || a->synced || a->joining > 0) continue;
    waiting = true;
    if (++a->missed >= 2)
      drop.push_back(id);
    else
      log_->warn("agent {} ({}) sent no (syn) for {} ms; the world steps without it", id, a->session->peer(),
                 options_.sync_timeout.count());
  }
  for (auto id : drop)
    drop_agent(id, "silent for " + std::to_string(2 * options_.sync_timeout.count()) + " ms in sync mode");
  if (!waiting) return;
  ++stats_.sync_timeouts;
  run_cycle();
}

void Server::arm_realtime_timer() {
  realtime_timer_.expires_at(realtime_timer_.expiry() + kCycle);
  if (realtime_timer_.expiry() < std::chrono::steady_clock::now() - 10 * kCycle)
    realtime_timer_.expires_after(kCycle);  // far behind (e.g. suspended): do not race to catch up
  realtime_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || stopped_) return;
    run_cycle();
    arm_realtime_timer();
  });
}

void Server::send_perception(Agent& agent) {
  const auto& type = world_.robot_model(*agent.robot);
  const physics::Perception& p = world_.perception(*agent.robot);
  std::optional<Identity> announce;
  if (p.initialized && agent.identity) announce = agent.identity;
  to_message(p, game_.state(), type, announce, game_.teams().names(), agent.wire, &agent.wire_spare);
  agent.wire.hears.swap(agent.hears);  // to_message left wire.hears empty; both keep their memory
  agent.hears.clear();
  agent.out.clear();
  proto::format_perception(agent.wire, agent.out);
  agent.session->send(agent.out);
}

void Server::send_hears() {
  // what each robot hears now goes with its next perception (see game::Radio)
  for (auto& [id, a] : agents_)
    if (a->robot) game_.hears(world_, *a->robot, a->hears);
}

// ---- monitors ---------------------------------------------------------------------------------

void Server::accept_monitor() {
  monitor_acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec || stopped_) return;
    const std::uint64_t id = next_id_++;
    auto monitor = std::make_unique<Monitor>();
    monitor->session = std::make_shared<gs::net::FramedSession>(
        std::move(socket), gs::net::SessionLimits{options_.max_frame, 64u << 20, options_.stall_timeout});
    monitor->session->on_frame([this, id](std::string_view text) { on_monitor_message(id, text); });
    monitor->session->on_close([this, id](const std::string& reason) {
      auto it = monitors_.find(id);
      if (it == monitors_.end()) return;
      log_->info("monitor {} ({}) left: {}", id, it->second->session->peer(), reason);
      monitors_.erase(it);
      stats_.monitors = monitors_.size();
    });
    log_->info("monitor {} connected from {}", id, monitor->session->peer());
    auto session = monitor->session;
    Monitor& m = *monitor;
    monitors_.emplace(id, std::move(monitor));
    stats_.monitors = monitors_.size();
    session->start();
    // a new monitor gets the whole state at once
    session->send(proto::format_monitor_message(monitor_full_state(world_, model_, game_.state(), game_.teams().names())));
    m.robots_version = robots_version_;
    m.full_next = false;
    accept_monitor();
  });
}

void Server::send_monitors() {
  if (monitors_.empty()) return;
  std::optional<std::string> full, update;
  for (auto& [id, m] : monitors_) {
    if (m->full_next || m->robots_version != robots_version_) {
      if (!full) full = proto::format_monitor_message(monitor_full_state(world_, model_, game_.state(), game_.teams().names()));
      m->session->send(*full);
      m->robots_version = robots_version_;
      m->full_next = false;
    } else {
      if (!update) update = proto::format_monitor_message(monitor_update(world_, model_, game_.state(), game_.teams().names()));
      m->session->send(*update);
    }
  }
}

void Server::write_monitor_log() {
  const double now = static_cast<double>(stats_.cycles) * std::chrono::duration<double>(kCycle).count();
  if (monitor_log_->write(world_, model_, game_.state(), game_.teams().names(), now, robots_version_)) return;
  log_->error("--monitor-log: writing {} failed after {} lines; the log stops here", monitor_log_->path(),
              monitor_log_->lines());
  monitor_log_.reset();
}

void Server::on_monitor_message(std::uint64_t id, std::string_view text) {
  auto it = monitors_.find(id);
  if (it == monitors_.end()) return;
  Monitor& monitor = *it->second;
  if (++monitor.messages_this_cycle > options_.max_messages_per_cycle) {
    log_->warn("dropping monitor {} ({}): flooding", id, monitor.session->peer());
    monitor.session->close("flooding");
    return;
  }
  auto parsed = proto::parse_trainer_commands(text);
  if (!parsed) {
    ++stats_.bad_messages;
    log_->warn("monitor {} ({}): skipped a command that does not parse: {}", id, monitor.session->peer(),
               parsed.error().message());
    return;
  }

  // what acts on the world waits for the cycle (see run_cycle); the rest acts now
  for (auto& command : parsed.value()) {
    if (std::holds_alternative<proto::KillSimCommand>(command)) {
      log_->info("monitor {} sent killsim", id);
      if (on_killsim_) on_killsim_();
      return;
    }
    if (std::holds_alternative<proto::ReqFullStateCommand>(command)) {
      monitor.full_next = true;
    } else if (const auto* unknown = std::get_if<proto::UnknownTrainerCommand>(&command)) {
      ++stats_.bad_messages;
      log_->warn("monitor {}: unknown command skipped: {}", id, gs::proto::print_sexp(unknown->tree));
    } else {
      trainer_incoming_.push_back({id, std::move(command)});
    }
  }
}

void Server::apply_trainer(std::uint64_t id, const proto::TrainerCommand& command) {
  if (const auto warning = game_.trainer(world_, command)) log_->warn("monitor {}: {}", id, *warning);
}

}  // namespace gs::sim::net
