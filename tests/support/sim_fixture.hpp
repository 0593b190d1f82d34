// A gaitswarm-sim server on 127.0.0.1 (ports chosen by the system) on its own thread, for
// end-to-end tests of the agent against the real server code. Its log goes to a string.
#pragma once

#include <future>
#include <memory>
#include <spdlog/sinks/ostream_sink.h>
#include <sstream>
#include <thread>

#include "sim_server/net/server.hpp"

namespace gs::testing {

/// The physics model, built once per test program.
inline const sim::physics::SimModel& sim_model() {
  static const sim::physics::SimModel model = sim::physics::make_sim_model();
  return model;
}

class SimFixture {
 public:
  explicit SimFixture(sim::net::ServerOptions options = {}, sim::physics::WorldOptions world = {}) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text_);
    log_ = std::make_shared<spdlog::logger>("sim-test", sink);
    options.bind = "127.0.0.1";
    options.agent_port = 0;
    options.monitor_port = 0;
    server_ = std::make_unique<sim::net::Server>(io_, sim_model(), world, options, log_);
    server_->start();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~SimFixture() { stop(); }

  /// Stops the server (idempotent); its sessions are closed.
  void stop() {
    if (!thread_.joinable()) return;
    net::asio::post(io_, [this] { server_->stop(); });
    thread_.join();
  }
  [[nodiscard]] unsigned short agent_port() const { return server_->agent_port(); }
  [[nodiscard]] unsigned short monitor_port() const { return server_->monitor_port(); }

  /// Runs `fn(world)` on the server's thread and returns its result.
  template <class F>
  auto on_world(F fn) {
    std::packaged_task<decltype(fn(server_->world()))()> task([&] { return fn(server_->world()); });
    auto result = task.get_future();
    net::asio::post(io_, [&task] { task(); });
    return result.get();
  }
  /// Everything the server logged so far.
  std::string logged() {
    return on_world([this](const sim::physics::World&) { return log_text_.str(); });
  }

 private:
  net::asio::io_context io_;
  std::ostringstream log_text_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<sim::net::Server> server_;
  std::thread thread_;
};

/// Sync mode with ground truth and robot collisions off: the training scene.
inline sim::net::ServerOptions training_server() {
  sim::net::ServerOptions o;
  o.sync = true;
  return o;
}
inline sim::physics::WorldOptions training_world() {
  sim::physics::WorldOptions w;
  w.robot_collisions = false;
  w.ground_truth = true;
  return w;
}

}  // namespace gs::testing
