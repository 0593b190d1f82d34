// The trainer's side of the monitor port (3200): places robots between trials with the real
// server's trainer commands, and drains the state stream the server sends to every monitor.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "agent/runtime/robot_link.hpp"
#include "common/net/blocking_client.hpp"
#include "proto/monitor_messages.hpp"

namespace gs::agent::runtime {

/// A connection to a server's monitor port.
class Trainer final : public TrainerLink {
 public:
  /// Connects within `timeout` and reads the server's first monitor message (its environment
  /// header says whether it offers the reset command). Throws net::NetError naming the address.
  Trainer(const std::string& host, unsigned short port, std::chrono::milliseconds timeout);

  /// Whether the server takes gaitswarm-sim's `(agent ... (reset X Y ROT))`, which puts a robot
  /// back standing with every joint at zero (its monitor header lists TrainerReset 1).
  [[nodiscard]] bool supports_reset() const override { return supports_reset_; }

  /// Sends trainer commands in one message. Throws net::NetError.
  void send(const std::vector<proto::TrainerCommand>& commands) override;

  /// Reads and discards every monitor message already waiting (the server streams one per
  /// cycle; a monitor that never reads would fill its queue). Returns how many it read.
  int drain() override;

 private:
  net::BlockingClient client_;
  bool supports_reset_ = false;
};

}  // namespace gs::agent::runtime
